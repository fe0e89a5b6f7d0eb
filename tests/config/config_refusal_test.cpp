// Table-driven refusals: each case edits the shipped simulator configuration
// and expects one line `FILE:LINE: KEY: what (expected ...)` naming the line
// and the key.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include <string>
#include <vector>

#include "config/loader.hpp"

namespace {

struct Case {
  const char* name;
  const char* find;     // a unique line of the shipped file ("" for append)
  const char* replace;  // what it becomes (may be several lines, or empty to delete)
  const char* key;      // the key the message must name ("" for a TOML syntax error)
  const char* what;     // a fragment the message must contain
  int line_offset;      // the error's line relative to the edited line; -1000: the section's header line
  const char* header;   // with line_offset -1000: the header line to find
};

constexpr Case kCases[] = {
    {"unknown key", "pulse_ms = 200", "pulse_ms = 200\npulse_mss = 200", "valve_terminal.pulse_mss", "unknown key", 1,
     ""},
    {"missing key", "unit_id = 1", "", "valve_terminal.unit_id", "missing key", -1000, "[valve_terminal]"},
    {"wrong type string", "pulse_ms = 200", "pulse_ms = \"200\"", "valve_terminal.pulse_ms", "is a string", 0, ""},
    {"wrong type bool", "min_clamp_pressure_kpa = 400", "min_clamp_pressure_kpa = true",
     "valve_terminal.min_clamp_pressure_kpa", "is a boolean", 0, ""},
    {"out of range", "pulse_ms = 200", "pulse_ms = 5", "valve_terminal.pulse_ms", "out of range (expected 20..2000)", 0,
     ""},
    {"negative timeout", "stroke_timeout_ms = 1500", "stroke_timeout_ms = -1500", "valve_terminal.stroke_timeout_ms",
     "out of range", 0, ""},
    {"float where integer", "poll_period_ms = 10", "poll_period_ms = 10.5", "valve_terminal.poll_period_ms",
     "expected an integer", 0, ""},
    {"bad modbus address", "clamp1_close = 0", "clamp1_close = 70000", "valve_terminal.map.coils.clamp1_close",
     "out of range (expected 0..65535)", 0, ""},
    {"negative modbus address", "carcass_present = 4", "carcass_present = -4",
     "valve_terminal.map.discrete_inputs.carcass_present", "out of range", 0, ""},
    {"modbus address twice", "clamp1_open = 1\nclamp2_close = 2", "clamp1_open = 0\nclamp2_close = 2",
     "valve_terminal.map.coils.clamp1_open", "used twice", 0, ""},
    {"unit id broadcast", "unit_id = 1", "unit_id = 0", "valve_terminal.unit_id", "out of range (expected 1..247)", 0,
     ""},
    {"transport unknown", "transport = \"tcp\"", "transport = \"ethercat\"", "valve_terminal.transport",
     "expected one of \"tcp\", \"rtu\"", 0, ""},
    {"timeout below pulse", "stroke_timeout_ms = 1500", "stroke_timeout_ms = 150", "valve_terminal.stroke_timeout_ms",
     "must exceed pulse_ms", 0, ""},
    {"duplicate key", "settle_ms = 1000", "settle_ms = 1000\nsettle_ms = 900", "", "", 1, ""},
    {"malformed toml", "poll_period_ms = 10", "poll_period_ms = ", "", "", 0, ""},
    {"unclosed array", "ratios = [0.30, 0.50, 0.60, 0.67, 0.77]", "ratios = [0.30, 0.50, 0.60", "", "", 1, ""},
    {"ratios not increasing", "ratios = [0.30, 0.50, 0.60, 0.67, 0.77]", "ratios = [0.30, 0.60, 0.50, 0.67, 0.77]",
     "cutting.ratios", "not increasing", 0, ""},
    {"ratios wrong count", "ratios = [0.30, 0.50, 0.60, 0.67, 0.77]", "ratios = [0.30, 0.50, 0.60, 0.67]",
     "cutting.ratios", "has 4 elements (expected 5", 0, ""},
    {"cut order twice", "order = [1, 2, 3, 4, 5, 6, 7]", "order = [1, 2, 3, 4, 5, 6, 6]", "cutting.order", "twice", 0,
     ""},
    {"start side", "start_side = \"low_y\"", "start_side = \"left\"", "cutting.start_side", "expected one of", 0, ""},
    {"heartbeat timeout too short",
     "heartbeat_timeout_ms = 500\nack_timeout_ms = 200\ncommand_retries = 2\n\n[cut_link]",
     "heartbeat_timeout_ms = 150\nack_timeout_ms = 200\ncommand_retries = 2\n\n[cut_link]",
     "scan_link.heartbeat_timeout_ms", "must exceed twice", 0, ""},
    {"quaternion not unit", "quaternion = [0, 1, 0, 0] }", "quaternion = [0, 0.9, 0, 0] }", "cutter.tool.quaternion",
     "not 1", 0, ""},
    {"park outside limits", "park_deg = [0, -30, 30, 0, 30, 0]\nspeed_mm_s = 500",
     "park_deg = [0, -120, 30, 0, 30, 0]\nspeed_mm_s = 500", "scan_robot.park_deg", "outside the joint limits", 0, ""},
    {"joint acceleration zero", "joint_accel_deg_s2 = [180, 180, 180, 310, 250, 350]",
     "joint_accel_deg_s2 = [180, 0, 180, 310, 250, 350]", "cut_robot.joint_accel_deg_s2", "out of range", 0, ""},
    {"path acceleration missing", "accel_mm_s2 = 1500\n", "", "cut_robot.accel_mm_s2", "missing key", -1000,
     "[cut_robot]"},
    {"joint limits inverted", "min_deg = [-170, -65, -180, -300, -130, -360]",
     "min_deg = [-170, 95, -180, -300, -130, -360]", "cut_robot.limits.max_deg", "axis 2", 1, ""},
    {"udp address", "udp_local = \"127.0.0.1:47001\"", "udp_local = \"127.0.0.1\"", "scan_link.udp_local",
     "not HOST:PORT", 0, ""},
    {"unknown section", "[timing]", "[timingg]", "timingg", "unknown key", 0, ""},
    {"missing section", "[timing]\ncontrol_period_ms = 4\n", "", "timing", "missing key", -1000, "# ovicut"},
    {"control period zero", "control_period_ms = 4", "control_period_ms = 0", "timing.control_period_ms",
     "out of range (expected 1..100)", 0, ""},
    {"capacity too small", "max_points_per_scan = 300000", "max_points_per_scan = 10", "capacity.max_points_per_scan",
     "out of range", 0, ""},
    {"scan pose twice", "area = 1\nindex = 2\n", "area = 1\nindex = 1\n", "scan.poses[1].index", "given twice", 1, ""},
    {"empty string", "model = \"ABB IRB 1600-10/1.45\"", "model = \"\"", "scan_robot.model", "is empty", 0, ""},
    {"scanner transport unknown", "transport = \"none\"", "transport = \"usb\"", "scanner.transport",
     "expected one of \"none\", \"tcp\"", 0, ""},
    {"scanner address without port", "address = \"127.0.0.1:47300\"", "address = \"127.0.0.1\"", "scanner.address",
     "not HOST:PORT", 0, ""},
    {"scanner address port out of range", "address = \"127.0.0.1:47300\"", "address = \"127.0.0.1:70000\"",
     "scanner.address", "port 1..65535", 0, ""},
    {"scanner address missing", "address = \"127.0.0.1:47300\"\n", "", "scanner.address", "missing key", -1000,
     "[scanner]"},
    {"calibration pose outside limits", "  [-41.783, 14.675, -11.706, 95.849, 87.804, 1.004],",
     "  [-41.783, -120.0, -11.706, 95.849, 87.804, 1.004],", "calibration.scan_robot_poses_deg",
     "row 1: axis 2 at -120.000 deg is outside the joint limits", 0, ""},
    {"calibration poses mismatch", "cut_robot_poses_deg = [\n", "cut_robot_poses_deg = [\n  [0, 0, 0, 0, 30, 0],\n",
     "calibration.cut_robot_poses_deg", "one cutting-robot pose per", 0, ""},
};

int line_of(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

class ConfigRefusal : public ::testing::TestWithParam<Case> {};

TEST_P(ConfigRefusal, NamesLineAndKey) {
  const Case& c = GetParam();
  std::string text(ovicut::config::embedded_sim_toml());
  const auto at = text.find(c.find);
  ASSERT_NE(at, std::string::npos) << "case text not found: " << c.find;
  ASSERT_EQ(text.find(c.find, at + 1), std::string::npos) << "case text not unique: " << c.find;
  text.replace(at, std::string(c.find).size(), c.replace);
  int line = line_of(text, at) + c.line_offset;
  if (c.line_offset == -1000) line = line_of(text, text.find(c.header));
  try {
    (void)ovicut::config::load_string(text, "cell.toml");
    FAIL() << c.name << ": accepted";
  } catch (const ovicut::config::ConfigError& e) {
    const std::string msg = e.what();
    std::string prefix = "cell.toml:" + std::to_string(line) + ": ";
    if (*c.key != '\0') prefix += std::string(c.key) + ": ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << c.name << "\n  got:  " << msg << "\n  want: " << prefix << "...";
    EXPECT_NE(msg.find(c.what), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n;
  for (const char* p = info.param.name; *p != '\0'; ++p)
    n += (std::isalnum(static_cast<unsigned char>(*p)) != 0) ? *p : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Table, ConfigRefusal, ::testing::ValuesIn(kCases), case_name);

}  // namespace

// [hmi] (docs/hmi.md): the listen address, and the rule that a page reachable
// from the plant network must have a token.
TEST(HmiConfig, ShippedSimFileListensOnLoopbackWithoutToken) {
  const auto c = ovicut::config::load_embedded_sim();
  EXPECT_EQ(c.hmi.listen, "127.0.0.1:8080");
  EXPECT_TRUE(c.hmi.token_file.empty());
  EXPECT_TRUE(ovicut::config::hmi_listen_is_loopback(c.hmi.listen));
}

TEST(HmiConfig, AbsentOrEmptyListenTurnsItOff) {
  std::string text(ovicut::config::embedded_sim_toml());
  const auto at = text.find("listen = \"127.0.0.1:8080\"");
  ASSERT_NE(at, std::string::npos);
  std::string empty = text;
  empty.replace(at, 25, "listen = \"\"");
  EXPECT_TRUE(ovicut::config::load_string(empty, "cell.toml").hmi.listen.empty());
  std::string none = text;
  none.replace(none.find("[hmi]"), 5, "");
  none.replace(none.find("listen = \"127.0.0.1:8080\""), 25, "");
  EXPECT_TRUE(ovicut::config::load_string(none, "cell.toml").hmi.listen.empty());
}

std::string hmi_refusal(const std::string& replacement) {
  std::string text(ovicut::config::embedded_sim_toml());
  const auto at = text.find("listen = \"127.0.0.1:8080\"");
  text.replace(at, 25, replacement);
  try {
    (void)ovicut::config::load_string(text, "cell.toml");
  } catch (const ovicut::config::ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(HmiConfig, NonLoopbackListenWithoutTokenFileIsRefused) {
  const std::string m = hmi_refusal("listen = \"0.0.0.0:8080\"");
  EXPECT_NE(m.find("hmi.listen: is not a loopback address and no token_file"), std::string::npos) << m;
  EXPECT_EQ(m.rfind("cell.toml:", 0), 0u) << m;
  EXPECT_NE(hmi_refusal("listen = \"10.1.2.3:80\"").find("not a loopback"), std::string::npos);
  // With a token file it is accepted (the file itself is checked at start-up).
  EXPECT_EQ(hmi_refusal("listen = \"0.0.0.0:8080\"\ntoken_file = \"/etc/ovicut/hmi.token\""), "accepted");
  // The command line's --hmi follows the same rule.
  ovicut::config::HmiConfig h;
  h.listen = "192.168.0.10:8080";
  EXPECT_THROW(ovicut::config::check_hmi_listen(h, "--hmi"), ovicut::config::ConfigError);
  h.listen = "127.0.0.2:8080";
  EXPECT_NO_THROW(ovicut::config::check_hmi_listen(h, "--hmi"));
}

TEST(HmiConfig, MalformedListenIsRefused) {
  EXPECT_NE(hmi_refusal("listen = \"localhost:8080\"").find("hmi.listen: host is not an IPv4"), std::string::npos);
  EXPECT_NE(hmi_refusal("listen = \"127.0.0.1\"").find("hmi.listen: is not HOST:PORT"), std::string::npos);
  EXPECT_NE(hmi_refusal("listen = \"127.0.0.1:0\"").find("port is not a number"), std::string::npos);
  EXPECT_NE(hmi_refusal("listen = \"127.0.0.256:80\"").find("host is not"), std::string::npos);
  EXPECT_NE(hmi_refusal("listen = 8080").find("hmi.listen: is an integer"), std::string::npos);
  EXPECT_NE(hmi_refusal("listen = \"127.0.0.1:8080\"\nport = 1").find("hmi.port: unknown key"), std::string::npos);
}

class HmiToken : public ::testing::Test {
 protected:
  std::string path = ::testing::TempDir() + "hmi_token_test.token";
  void write(const char* text, mode_t mode) {
    ::unlink(path.c_str());
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text, f);
    std::fclose(f);
    ASSERT_EQ(::chmod(path.c_str(), mode), 0);
  }
  std::string refusal() {
    try {
      (void)ovicut::config::read_hmi_token(path);
    } catch (const ovicut::config::ConfigError& e) {
      return e.what();
    }
    return "accepted";
  }
  void TearDown() override { ::unlink(path.c_str()); }
};

TEST_F(HmiToken, PrivateFileIsRead) {
  write("0123456789abcdef-token\n", 0600);
  EXPECT_EQ(ovicut::config::read_hmi_token(path), "0123456789abcdef-token");
  write("0123456789abcdef-token", 0400);
  EXPECT_EQ(ovicut::config::read_hmi_token(path), "0123456789abcdef-token");
}

TEST_F(HmiToken, ReadableByGroupOrOthersIsRefused) {
  write("0123456789abcdef-token\n", 0640);
  EXPECT_NE(refusal().find("hmi.token_file: mode 0640 lets group or others read it"), std::string::npos) << refusal();
  write("0123456789abcdef-token\n", 0604);
  EXPECT_NE(refusal().find("mode 0604"), std::string::npos) << refusal();
  EXPECT_EQ(refusal().rfind(path + ": ", 0), 0u);
}

TEST_F(HmiToken, MissingShortOrBlankTokenIsRefused) {
  ::unlink(path.c_str());
  EXPECT_NE(refusal().find("cannot be read"), std::string::npos);
  write("short\n", 0600);
  EXPECT_NE(refusal().find("shorter than 16"), std::string::npos);
  write("0123456789 abcdef-token\n", 0600);
  EXPECT_NE(refusal().find("blank or non-printable"), std::string::npos);
}
