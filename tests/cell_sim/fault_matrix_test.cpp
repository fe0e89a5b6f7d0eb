// The fault matrix: every simulator fault injected in every phase of the
// carcass cycle. Each run must end in the documented state (docs/cell.md,
// "Fault matrix") with the documented alarm, with no interlock breach seen by
// the monitor, and with a complete journal. The in-process valve terminal runs
// in simulated time; the real Modbus TCP path is covered by FullCycle and by
// the fieldbus tests. Under the sanitizers each fault runs in its default
// phase only, to keep CI's time.
#include <set>

#include "sim_fixture.hpp"

using namespace ovicut;

namespace {

struct Expectation {
  std::set<std::string> alarms;  // one of these must be raised
  bool aborts = false;           // ends Aborted (E-stop), else Held
};

Expectation expected(const std::string& f) {
  if (f == "clamp_stuck") return {{"CLAMP_TIMEOUT"}};
  if (f == "limit_switch_stuck") return {{"CLAMP_TIMEOUT", "CLAMP_SENSOR_DISAGREE"}};
  if (f == "both_switches_on") return {{"CLAMP_SENSOR_DISAGREE"}};
  if (f == "pressure_loss") return {{"PRESSURE_LOW"}};
  if (f == "supply_loss") return {{"SUPPLY_LOW", "PRESSURE_LOW", "CLAMP_TIMEOUT"}};
  if (f == "connection_drop" || f == "slow_responses") return {{"VALVE_TERMINAL_LOST"}};
  if (f == "estop") return {{"ESTOP"}, true};
  if (f == "guard_open") return {{"GUARD_OPEN"}};
  if (f == "carcass_absent") return {{"CARCASS_LOST"}};
  if (f == "cutter_fault") return {{"CUTTER_FAULT"}};
  if (f.find("heartbeat_stops") != std::string::npos) return {{"ROBOT_HEARTBEAT_LOST"}};
  if (f.find("command_refused") != std::string::npos) return {{"ROBOT_COMMAND_FAILED"}};
  if (f.find("stop_mid_path") != std::string::npos) return {{"ROBOT_FAULT", "ROBOT_COMMAND_FAILED"}};
  if (f.find("fault_reported") != std::string::npos) return {{"ROBOT_FAULT"}};
  if (f == "scan_failed") return {{"SCAN_FAILED"}};
  if (f == "plan_rejected") return {{"PLAN_REJECTED"}};
  if (f == "calibration_expired") return {{"CALIBRATION_INVALID"}};
  return {};
}

bool harmless(const std::string& f, app::Phase p) {
  using P = app::Phase;
  const bool after_cut = p == P::CutterPark || p == P::Sterilise || p == P::Unclamp;
  const bool after_scan = p >= P::ScanPark;
  if (f == "scan_failed") return after_scan;  // no scan left to fail
  if (f == "plan_rejected") return p >= P::Plan;
  if (f == "cutter_fault") return after_cut;         // the cutter is not used again
  if (f == "scan_robot.stop_mid_path") return true;  // the scanning robot runs no paths
  if (f == "cut_robot.stop_mid_path") return after_cut;
  if (f == "scan_robot.command_refused") return after_scan;  // no scanning-robot command left
  if (f == "scan_robot.fault_reported" || f == "scan_robot.heartbeat_stops") return false;
  if (f == "cut_robot.command_refused") return p == P::Unclamp;  // the cutting robot is parked: no command left
  if (f == "limit_switch_stuck") return p == P::Unclamp;         // the closed switch goes off anyway
  if (f == "carcass_absent") return p == P::Unclamp;             // the carcass leaves as it should
  if (f == "pressure_loss") return p == P::Unclamp;              // the clamp is opening anyway
  if (f == "both_switches_on") return false;
  return false;
}

struct Case {
  std::string fault;
  app::Phase phase;
};

std::vector<Case> cases() {
  std::vector<Case> out;
#ifdef OVICUT_SANITIZED
  for (const auto& f : simulation::sim_fault_names()) {
    if (f != "calibration_expired") out.push_back({f, app::Phase::ScanMove});
  }
#else
  const app::Phase phases[] = {app::Phase::Clamp,  app::Phase::ScanMove,  app::Phase::Plan,
                               app::Phase::CutRun, app::Phase::Sterilise, app::Phase::Unclamp};
  for (const auto& f : simulation::sim_fault_names()) {
    if (f == "calibration_expired") continue;  // not a plant fault: FaultMatrix.CalibrationExpired
    for (auto p : phases) out.push_back({f, p});
  }
#endif
  return out;
}

class FaultMatrix : public ::testing::TestWithParam<Case> {};

TEST_P(FaultMatrix, EndsDocumented) {
  const Case c = GetParam();
  const auto cfg = config::load_embedded_sim();
  const auto dir = test::scratch_dir("fault-" + c.fault + "-" + app::to_string(c.phase));
  simulation::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.journal = dir + "/j.journal";
  o.faults.push_back(simulation::SimFault{c.fault, c.phase, 1});
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.interlock_violations, 0u) << (r.violations.empty() ? "" : r.violations[0]);
  ASSERT_EQ(r.carcasses.size(), 1u) << "end state " << r.end_state;
  const auto& k = r.carcasses[0];
  std::set<std::string> raised;
  for (int i = 0; i < k.alarm_count; ++i) raised.insert(app::to_string(k.alarms[static_cast<std::size_t>(i)]));
  std::string list;
  for (const auto& a : raised) list += a + " ";
  if (harmless(c.fault, c.phase)) {
    EXPECT_TRUE(k.completed) << "alarms: " << list << "end " << r.end_state;
  } else {
    const Expectation e = expected(c.fault);
    EXPECT_FALSE(k.completed) << "the fault had no effect; end " << r.end_state;
    bool hit = false;
    for (const auto& a : e.alarms) hit = hit || raised.count(a) > 0;
    EXPECT_TRUE(hit) << "alarms: " << list;
    EXPECT_EQ(r.end_state, e.aborts ? "Aborted" : "Held") << "alarms: " << list;
  }
  test::expect_complete_journal(test::read_records(o.journal));
  std::filesystem::remove_all(dir);
}

std::string name(const ::testing::TestParamInfo<Case>& i) {
  std::string n = i.param.fault + "_in_" + app::to_string(i.param.phase);
  for (auto& ch : n) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(AllFaults, FaultMatrix, ::testing::ValuesIn(cases()), name);

// Production refuses an expired calibration before any motion.
TEST(FaultMatrixCalibration, ExpiredCalibrationStopsBeforeMotion) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.faults.push_back(simulation::SimFault{"calibration_expired", app::Phase::None, 1});
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_TRUE(r.carcasses.empty());
  EXPECT_EQ(r.end_state, "Stopped");
  EXPECT_TRUE(sim.cell().alarms().active(app::AlarmCode::CalibrationInvalid) || sim.cell().alarms().raised_total() > 0);
  EXPECT_FALSE(r.ok);
}

}  // namespace
