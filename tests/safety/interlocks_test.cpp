// Every rule of the interlock table against the inputs that should trip it,
// and the all-healthy case that must allow each request.
#include <gtest/gtest.h>

#include <cstring>

#include "app/safety/interlocks.hpp"

using namespace ovicut::app;

namespace {

InterlockInputs healthy_cutting() {
  InterlockInputs in;
  in.terminal_ok = in.estop_ok = in.guard_ok = in.carcass_present = true;
  in.clamps_closed = in.clamp_pressure_ok = in.supply_ok = in.clamp_switches_ok = in.clamped = true;
  in.scan_link_ok = in.cut_link_ok = true;
  in.scan_parked = true;
  in.cut_parked = false;
  in.fresh_scan = true;
  in.in_cut_window = true;
  return in;
}

const char* rule_of(const Request& r, const InterlockInputs& in) {
  const InterlockRule* x = check(r, in);
  return x == nullptr ? "" : x->id;
}

const Request kCutPath{RequestKind::CutPath, Robot::Cutting, false};
const Request kCutMove{RequestKind::RobotMotion, Robot::Cutting, false};
const Request kScanMove{RequestKind::RobotMotion, Robot::Scanning, false};
const Request kCutter{RequestKind::CutterOn, Robot::Cutting, false};
const Request kOpen{RequestKind::ClampOpen, Robot::Cutting, false};

}  // namespace

TEST(Interlocks, TableHasEveryRule) {
  int n = 0;
  const InterlockRule* t = interlock_table(&n);
  ASSERT_EQ(n, 10);
  const char* ids[] = {"I1", "I2", "I3", "I4", "I5", "I6", "I7", "I8", "I9", "C1"};
  for (int i = 0; i < n; ++i) EXPECT_STREQ(t[i].id, ids[i]);
}

TEST(Interlocks, HealthyCuttingAllowsCutAndCutter) {
  const auto in = healthy_cutting();
  EXPECT_STREQ(rule_of(kCutPath, in), "");
  EXPECT_STREQ(rule_of(kCutter, in), "");
  EXPECT_STREQ(rule_of(kCutMove, in), "");
}

TEST(Interlocks, I1SafetyUnhealthyOrUnknown) {
  auto in = healthy_cutting();
  in.estop_ok = false;
  EXPECT_STREQ(rule_of(kCutMove, in), "I1");
  in = healthy_cutting();
  in.guard_ok = false;
  EXPECT_STREQ(rule_of(kScanMove, in), "I1");
  in = healthy_cutting();
  in.terminal_ok = false;                                                                     // unknown
  EXPECT_STREQ(rule_of(Request{RequestKind::RobotMotion, Robot::Scanning, true}, in), "I1");  // even a park
}

TEST(Interlocks, I2CuttingRobotNeedsClampsAndParkedScanner) {
  auto in = healthy_cutting();
  in.clamps_closed = false;
  EXPECT_STREQ(rule_of(kCutMove, in), "I2");
  in = healthy_cutting();
  in.clamp_pressure_ok = false;
  EXPECT_STREQ(rule_of(kCutMove, in), "I2");
  in = healthy_cutting();
  in.scan_parked = false;
  EXPECT_STREQ(rule_of(kCutMove, in), "I2");
  // parking toward the safe zone is not leaving it
  EXPECT_STREQ(rule_of(Request{RequestKind::RobotMotion, Robot::Cutting, true}, in), "");
}

TEST(Interlocks, I3ScanningRobotNeedsParkedCutter) {
  auto in = healthy_cutting();
  in.cut_parked = false;
  EXPECT_STREQ(rule_of(kScanMove, in), "I3");
  in.cut_parked = true;
  EXPECT_STREQ(rule_of(kScanMove, in), "");
  in.cut_moving = true;
  EXPECT_STREQ(rule_of(kScanMove, in), "I3");
}

TEST(Interlocks, I4ClampOpensOnlyWithCutterParked) {
  auto in = healthy_cutting();
  EXPECT_STREQ(rule_of(kOpen, in), "I4");
  in.cut_parked = true;
  EXPECT_STREQ(rule_of(kOpen, in), "");
}

TEST(Interlocks, I5NeverBothSolenoids) {
  auto in = healthy_cutting();
  in.cut_parked = true;
  EXPECT_STREQ(rule_of(Request{RequestKind::BothSolenoids, Robot::Cutting, false}, in), "I5");
}

TEST(Interlocks, I6HeartbeatOrTerminal) {
  auto in = healthy_cutting();
  in.cut_link_ok = false;
  EXPECT_STREQ(rule_of(kCutter, in), "I6");
  EXPECT_STREQ(rule_of(kCutMove, in), "I6");
  EXPECT_STREQ(must_stop(in)->id, "I6");
}

TEST(Interlocks, I7WhileClamped) {
  auto in = healthy_cutting();
  in.clamp_switches_ok = false;
  EXPECT_STREQ(rule_of(kCutter, in), "I7");
  EXPECT_STREQ(must_stop(in)->id, "I7");
  in = healthy_cutting();
  in.supply_ok = false;
  EXPECT_STREQ(must_stop(in)->id, "I7");
  in = healthy_cutting();
  EXPECT_EQ(must_stop(in), nullptr);
}

TEST(Interlocks, I8NoCutWithoutFreshScan) {
  auto in = healthy_cutting();
  in.fresh_scan = false;
  EXPECT_STREQ(rule_of(kCutPath, in), "I8");
  EXPECT_STREQ(rule_of(kCutMove, in), "");  // a transit is not a cut
}

TEST(Interlocks, I9CutterOnlyInTheCutWindow) {
  auto in = healthy_cutting();
  in.in_cut_window = false;
  EXPECT_STREQ(rule_of(kCutter, in), "I9");
  in = healthy_cutting();
  in.scan_parked = false;
  EXPECT_STREQ(rule_of(kCutter, in), "I9");
}

TEST(Interlocks, C1Calibration) {
  InterlockInputs in;
  in.mode = Mode::Calibration;
  in.terminal_ok = in.estop_ok = in.guard_ok = in.scan_link_ok = in.cut_link_ok = true;
  EXPECT_STREQ(rule_of(kScanMove, in), "");  // I3 does not apply in calibration
  in.cut_moving = true;
  EXPECT_STREQ(rule_of(kScanMove, in), "C1");
  in.cut_moving = false;
  in.carcass_present = true;
  EXPECT_STREQ(rule_of(kCutMove, in), "C1");
  in.carcass_present = false;
  EXPECT_STREQ(rule_of(kCutter, in), "C1");
}

// Exhaustive over the boolean inputs that matter: whatever the table allows
// must satisfy the spec's wording for the cutter (I9 with I2's conditions).
TEST(Interlocks, CutterNeverAllowedOutsideItsConditions) {
  for (int bits = 0; bits < (1 << 10); ++bits) {
    InterlockInputs in = healthy_cutting();
    bool* f[] = {&in.terminal_ok, &in.estop_ok,    &in.guard_ok,      &in.clamps_closed, &in.clamp_pressure_ok,
                 &in.supply_ok,   &in.scan_parked, &in.in_cut_window, &in.scan_link_ok,  &in.cut_link_ok};
    for (int k = 0; k < 10; ++k) *f[k] = (bits >> k & 1) != 0;
    const bool allowed = check(kCutter, in) == nullptr;
    const bool spec = in.terminal_ok && in.estop_ok && in.guard_ok && in.clamps_closed && in.clamp_pressure_ok &&
                      in.supply_ok && in.scan_parked && in.in_cut_window && in.scan_link_ok && in.cut_link_ok;
    EXPECT_EQ(allowed, spec) << "bits " << bits;
  }
}
