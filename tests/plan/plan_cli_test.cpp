// `ovicut plan` end to end, as a plant runs it: a scan folder of simulated
// scans and a calib.json in, plan.json, the picture and the RAPID module out;
// a refused plan exits 1 naming what is wrong and writes no plan file; a
// malformed scan exits 2 naming the file.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/calibration/calib_json.hpp"
#include "plan_fixture.hpp"
#include "sim/scanner/scan_folder_writer.hpp"

namespace ovicut {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs ovicut with args; returns the exit status (-1: killed or timed out)
// and its standard error.
int run_ovicut(const std::vector<std::string>& args, const std::string& err_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(OVICUT_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(OVICUT_BINARY, argv.data());
    _exit(127);
  }
  int st = 0;
  for (int i = 0; i < 6000; ++i) {  // 60 s at most
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

class PlanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ovicut-plan-cli-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const config::CellConfig& cfg = test::sim_config();
    app::CalibFile c;
    c.X = cfg.sim.true_X;
    c.Y = cfg.sim.true_Y;
    c.Z = cfg.sim.true_Z;
    c.samples = 30;
    c.date = "2026-12-13T00:00:00Z";
    ASSERT_TRUE(app::write_calib_json(calib(), c).has_value());
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write_scans(const sim::CarcassModel& carcass, const std::string& name) {
    sim::ScanSet set;
    ASSERT_TRUE(sim::simulate_scans(test::sim_config(), carcass, 21, set).has_value());
    ASSERT_TRUE(sim::write_scan_folder(path(name), set, sim::ScanFileFormat::PlyBinary).has_value());
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string calib() const { return path("calib.json"); }

  fs::path dir_;
};

TEST_F(PlanCli, ScansToPlanPictureAndRapid) {
  write_scans(sim::CarcassModel::nominal(), "scans");
  const int rc = run_ovicut({"plan", "--scans", path("scans"), "--calib", calib(), "--out", path("plan.json"), "--svg",
                             path("plan.svg"), "--rapid", path("plan.mod")},
                            path("err.txt"));
  ASSERT_EQ(rc, 0) << slurp(path("err.txt"));
  const auto j = nlohmann::json::parse(slurp(path("plan.json")));
  EXPECT_EQ(j.at("frame"), "O2");
  EXPECT_EQ(j.at("units"), "mm");
  const auto& lm = j.at("landmarks");
  EXPECT_LT(lm.at("z_neck").get<double>(), lm.at("z_foreleg").get<double>());
  EXPECT_LT(lm.at("z_foreleg").get<double>(), lm.at("z_hindleg").get<double>());
  // each tip says how whole its band is seen: a round end of the model's
  // 20-25 mm, its band centred on it within the refusal threshold
  for (const char* tip : {"foreleg_tip_low_y", "foreleg_tip_high_y"}) {
    const auto& t = lm.at("support").at(tip);
    EXPECT_GT(t.at("points").get<int>(), 0) << tip;
    EXPECT_NEAR(t.at("end_radius_mm").get<double>(), 22.5, 4.0) << tip;
    EXPECT_LE(std::abs(t.at("band_shift_mm").get<double>()), 2.0) << tip;
    EXPECT_GE(t.at("beyond_seen_mm2").get<double>(), 0.0) << tip;
    EXPECT_LE(std::abs(t.at("hole_shift_mm").get<double>()), 1.0) << tip;
  }
  EXPECT_FALSE(lm.at("support").at("z_neck").contains("band_shift_mm"));
  ASSERT_EQ(j.at("cuts").size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    const auto& c = j.at("cuts")[i];
    EXPECT_EQ(c.at("id").get<int>(), static_cast<int>(i) + 1);  // id order
    ASSERT_GE(c.at("waypoints").size(), 5u);
    for (const auto& w : c.at("waypoints")) {
      const auto q = w.at("q").get<std::vector<double>>();
      ASSERT_EQ(q.size(), 4u);
      EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-6);
      EXPECT_EQ(w.at("p").size(), 3u);
    }
    EXPECT_TRUE(c.contains("approach") && c.contains("retract") && c.contains("plane"));
  }
  EXPECT_GT(j.at("points_in").get<double>(), j.at("points_used").get<double>());
  const std::string svg = slurp(path("plan.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(slurp(path("plan.mod")).find("ENDMODULE"), std::string::npos);
  // nothing half-written left beside the outputs
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(PlanCli, RefusedPlanSaysWhichAndWritesNoPlan) {
  write_scans(sim::CarcassModel::nominal(), "scans");
  // A cell whose envelope the nominal carcass (1150 mm) exceeds.
  std::string text(config::embedded_sim_toml());
  const std::string from = "height_max_mm = 1500";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "height_max_mm = 1000");
  std::ofstream(path("cell.toml")) << text;
  std::ofstream(path("plan.json")) << "old";  // a plan file from before stays as it was
  const int rc = run_ovicut(
      {"plan", "--config", path("cell.toml"), "--scans", path("scans"), "--calib", calib(), "--out", path("plan.json")},
      path("err.txt"));
  EXPECT_EQ(rc, 1);
  const std::string err = slurp(path("err.txt"));
  EXPECT_NE(err.find("height out of range"), std::string::npos) << err;
  EXPECT_EQ(slurp(path("plan.json")), "old");
}

TEST_F(PlanCli, MalformedScanNamesTheFile) {
  write_scans(sim::CarcassModel::nominal(), "scans");
  // cut the first scan short: its header promises more points than it holds
  std::string first;
  for (const auto& e : fs::directory_iterator(path("scans")))
    if (e.path().extension() == ".ply" && (first.empty() || e.path().string() < first)) first = e.path().string();
  ASSERT_FALSE(first.empty());
  fs::resize_file(first, fs::file_size(first) / 2);
  const int rc =
      run_ovicut({"plan", "--scans", path("scans"), "--calib", calib(), "--out", path("plan.json")}, path("err.txt"));
  EXPECT_EQ(rc, 2);
  const std::string err = slurp(path("err.txt"));
  EXPECT_NE(err.find(fs::path(first).filename().string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(path("plan.json")));
}

}  // namespace
}  // namespace ovicut
