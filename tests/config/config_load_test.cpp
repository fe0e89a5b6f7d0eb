#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <cmath>

#include "config/loader.hpp"

using namespace ovicut;

// The shipped files must load, and carry the spec's defaults.
TEST(ConfigLoad, EmbeddedSimConfigLoads) {
  const config::CellConfig c = config::load_embedded_sim();
  EXPECT_EQ(c.valve_terminal.unit_id, 1);
  EXPECT_EQ(c.valve_terminal.pulse_ms, 200);
  EXPECT_EQ(c.valve_terminal.stroke_timeout_ms, 1500);
  EXPECT_EQ(c.valve_terminal.settle_ms, 1000);
  EXPECT_EQ(c.valve_terminal.min_clamp_pressure_kpa, 400);
  EXPECT_EQ(c.valve_terminal.min_supply_pressure_kpa, 450);
  EXPECT_EQ(c.valve_terminal.map.cutter_on, 4);
  EXPECT_EQ(c.valve_terminal.map.cutter_running, 7);
  EXPECT_EQ(c.valve_terminal.map.clamp2_pressure, 2);
  EXPECT_EQ(c.safety.debounce_ms, 20);
  EXPECT_EQ(c.scan_link.heartbeat_period_ms, 100);
  EXPECT_EQ(c.scan_link.heartbeat_timeout_ms, 500);
  EXPECT_EQ(c.timing.control_period_ms, 4);
  EXPECT_EQ(c.scan.poses.size(), 25u);
  EXPECT_DOUBLE_EQ(c.scan.hold_s, 2.0);
  EXPECT_GE(c.capacity.max_points_per_scan, 300000);
  EXPECT_GE(c.capacity.max_scans, 25);
  EXPECT_DOUBLE_EQ(c.cutting.ratios[0], 0.30);
  EXPECT_DOUBLE_EQ(c.cutting.ratios[4], 0.77);
  EXPECT_DOUBLE_EQ(c.cutting.neck_ratio, 0.20);
  EXPECT_DOUBLE_EQ(c.cut_robot.opw.c3, 1142.5);
  EXPECT_NEAR(c.cut_robot.opw.offsets[2], -kPi / 2, 1e-12);
  EXPECT_NEAR(c.scan_robot.limits.max[1], deg2rad(150), 1e-12);
  EXPECT_EQ(c.calibration.max_age_days, 30);
  // the pose tables give proper rotations
  for (const auto& p : c.scan.poses) {
    EXPECT_NEAR((p.flange.R * p.flange.R.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(p.flange.R.determinant(), 1.0, 1e-12);
  }
  EXPECT_NEAR(c.sim.true_Y.t.x(), 2701.5, 1e-9);
}

TEST(ConfigLoad, ShippedFilesLoad) {
  for (const char* name : {"/config/cell.sim.toml", "/config/cell.example.toml", "/config/cell.fastscan.toml"}) {
    SCOPED_TRACE(name);
    const std::string path = std::string(OVICUT_SOURCE_DIR) + name;
    EXPECT_NO_THROW({
      const auto c = config::load_file(path);
      EXPECT_EQ(c.source, path);
    });
  }
}

TEST(ConfigLoad, EmbeddedEqualsShippedFile) {
  const auto a = config::load_embedded_sim();
  const auto b = config::load_file(std::string(OVICUT_SOURCE_DIR) + "/config/cell.sim.toml");
  EXPECT_EQ(a.scan.poses.size(), b.scan.poses.size());
  EXPECT_EQ(a.name, b.name);
}

TEST(ConfigLoad, FastScanDiffersOnlyInTheHold) {
  // The fast-scanner file is the simulator's file with a 0.3 s hold: compare
  // the text with the name, the header comment and the hold put back.
  const auto read = [](const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  const auto body = [](std::string t) { return t.substr(t.find("name = ")); };
  std::string fast = body(read(std::string(OVICUT_SOURCE_DIR) + "/config/cell.fastscan.toml"));
  const std::string sim = body(read(std::string(OVICUT_SOURCE_DIR) + "/config/cell.sim.toml"));
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"name = \"sim-cell-fastscan\"", "name = \"sim-cell\""},
        {"hold_s = 0.3\n", "hold_s = 2.0\n"}}) {
    const auto at = fast.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    fast.replace(at, from.size(), to);
  }
  EXPECT_EQ(fast, sim);
  EXPECT_DOUBLE_EQ(config::load_file(std::string(OVICUT_SOURCE_DIR) + "/config/cell.fastscan.toml").scan.hold_s, 0.3);
}

TEST(ConfigLoad, ScannerTransport) {
  const auto sim = config::load_embedded_sim();
  EXPECT_EQ(sim.scanner.transport, config::ScannerTransport::None);
  const auto ex = config::load_file(std::string(OVICUT_SOURCE_DIR) + "/config/cell.example.toml");
  EXPECT_EQ(ex.scanner.transport, config::ScannerTransport::Tcp);
  EXPECT_EQ(ex.scanner.host, "192.168.10.20");
  EXPECT_EQ(ex.scanner.port, 47300);
  std::string text(config::embedded_sim_toml());
  const std::string from = "address = \"127.0.0.1:47300\"";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "address = \"[::1]:9\"");
  const auto v6 = config::load_string(text, "t.toml");
  EXPECT_EQ(v6.scanner.host, "::1");
  EXPECT_EQ(v6.scanner.port, 9);
}

TEST(ConfigLoad, RpyConvention) {
  // rpy_deg = [roll, pitch, yaw] means R = Rz(yaw) Ry(pitch) Rx(roll).
  std::string text(config::embedded_sim_toml());
  const std::string from = "tool = { position_mm = [0, 0, 150], quaternion = [0, 1, 0, 0] }";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "tool = { position_mm = [1, 2, 3], rpy_deg = [0, 0, 90] }");
  const auto c = config::load_string(text, "t.toml");
  const Vec3 x = c.cutter.tool.R * Vec3::UnitX();
  EXPECT_NEAR(x.y(), 1.0, 1e-12);  // x turned onto y by the yaw
  EXPECT_NEAR(c.cutter.tool.t.z(), 3.0, 1e-12);
}

TEST(ConfigLoad, MissingFileNamesIt) {
  try {
    config::load_file("/nonexistent/cell.toml");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/cell.toml:1: ", 0), 0u) << e.what();
  }
}
