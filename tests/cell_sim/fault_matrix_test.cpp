// The fault matrix: every simulator fault injected in every phase of the
// carcass cycle. Each run must end in the documented state (docs/cell.md,
// "Fault matrix") with the documented alarm, with no interlock breach seen by
// the plant monitor (sim/plant_monitor), and with a complete journal. A
// must-stop fault (E-stop, guard, a robot's heartbeat, the valve terminal,
// clamp pressure, supply or switches) must also show at the plant: both robots
// standing and the cutter coil off within the rule's reaction bound, no clamp
// solenoid switched on while the cause lasts. Run as one process, the test
// prints the median and maximum reaction per rule (docs/cell.md). The in-process valve terminal runs
// in simulated time; the real Modbus TCP path is covered by FullCycle and by
// the fieldbus tests. Under the sanitizers each fault runs in its default
// phase only, to keep CI's time.
#include <algorithm>
#include <map>
#include <set>

#include "app/cell/cell_status.hpp"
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
  // Sterilise lasts only until the robot takes the command: its dwell
  // overlaps the unclamp (docs/cell.md), so a clamp fault injected there
  // meets opening clamps, as in Unclamp.
  const bool opening = p == P::Unclamp || p == P::Sterilise;
  if (f == "limit_switch_stuck") return opening;  // the closed switch goes off anyway
  if (f == "carcass_absent") return opening;      // the carcass leaves as it should
  if (f == "pressure_loss") return opening;       // the clamp is opening anyway
  if (f == "both_switches_on") return false;
  return false;
}

// The plant-side rule whose must-stop episode the fault opens, or "".
std::string must_stop_rule(const std::string& f) {
  if (f == "estop" || f == "guard_open") return "I1";
  if (f == "connection_drop" || f == "slow_responses" || f.find("heartbeat_stops") != std::string::npos) return "I6";
  if (f == "pressure_loss" || f == "supply_loss" || f == "both_switches_on" || f == "limit_switch_stuck") return "I7";
  return "";
}

// Reactions over the whole matrix, per rule and cause (printed at the end).
std::map<std::string, std::vector<double>>& reaction_log() {
  static std::map<std::string, std::vector<double>> log;
  return log;
}

class ReactionSummary : public ::testing::Environment {
 public:
  void TearDown() override {
    if (reaction_log().empty()) return;
    std::printf("| rule | cause | episodes with motion | median ms | max ms | bound ms |\n");
    for (auto& [key, v] : reaction_log()) {
      std::vector<double> ms;
      double bound = 0;
      for (std::size_t i = 0; i + 1 < v.size(); i += 2) {
        ms.push_back(v[i]);
        bound = v[i + 1];
      }
      std::sort(ms.begin(), ms.end());
      std::printf("| %s | %zu | %.1f | %.1f | %.0f |\n", key.c_str(), ms.size(), ms[ms.size() / 2], ms.back(), bound);
    }
  }
};
[[maybe_unused]] const auto* const kSummary = ::testing::AddGlobalTestEnvironment(new ReactionSummary);

struct Case {
  std::string fault;
  app::Phase phase;
};

std::vector<Case> cases() {
  std::vector<Case> out;
#ifdef OVICUT_SANITIZED
  for (const auto& f : simulation::sim_fault_names()) {
    if (f != "calibration_expired" && f != "calibration_expires") out.push_back({f, app::Phase::ScanMove});
  }
#else
  const app::Phase phases[] = {app::Phase::Clamp,  app::Phase::ScanMove,  app::Phase::Plan,
                               app::Phase::CutRun, app::Phase::Sterilise, app::Phase::Unclamp};
  for (const auto& f : simulation::sim_fault_names()) {
    if (f == "calibration_expired" || f == "calibration_expires") continue;  // not plant faults: below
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
  // The plant's side of the reaction: every must-stop episode that found
  // something moving ended with both robots standing and the cutter coil off
  // within its bound (a late one is also a monitor violation above).
  const std::string rule = must_stop_rule(c.fault);
  for (const auto& e : r.reactions) {
    if (!e.had_motion) continue;
    EXPECT_GE(e.reaction_ms, 0) << e.cause << ": the robots and the cutter never stopped";
    EXPECT_LE(e.robots_ms, e.bound_ms) << e.cause << ": the robots";
    EXPECT_LE(e.cutter_ms, e.cutter_bound_ms) << e.cause << ": the cutter coil";
    if (e.reaction_ms >= 0) {
      auto& log = reaction_log()[std::string(sim::to_string(e.rule)) + " | " + e.cause];
      log.push_back(e.reaction_ms);
      log.push_back(std::max(e.bound_ms, e.cutter_bound_ms));
    }
  }
  // I7's causes count only while clamped (not while closing, not while opening).
  const bool clamped =
      c.phase != app::Phase::Clamp && c.phase != app::Phase::Unclamp && c.phase != app::Phase::Sterilise;
  if (!rule.empty() && !harmless(c.fault, c.phase) && (rule != "I7" || clamped)) {
    bool seen = false;
    for (const auto& e : r.reactions) seen = seen || sim::to_string(e.rule) == rule;
    EXPECT_TRUE(seen) << "the plant monitor saw no " << rule << " cause for " << c.fault;
  }
  const auto records = test::read_records(o.journal);
  test::expect_complete_journal(records);
  // A failed scan's alarm carries the scanner's reason into the journal.
  if (c.fault == "scan_failed" && !harmless(c.fault, c.phase)) {
    bool with_reason = false;
    for (const auto& rec : records)
      with_reason = with_reason || (rec.type == app::RecordType::Alarm &&
                                    std::string(rec.text) == "SCAN_FAILED: injected scan failure (simulator)");
    EXPECT_TRUE(with_reason) << "no SCAN_FAILED record with the scanner's reason";
  }
  std::filesystem::remove_all(dir);
}

std::string name(const ::testing::TestParamInfo<Case>& i) {
  std::string n = i.param.fault + "_in_" + app::to_string(i.param.phase);
  for (auto& ch : n) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(AllFaults, FaultMatrix, ::testing::ValuesIn(cases()), name);

// The calibration passes its age limit while the cell cuts carcass 1: that
// carcass finishes, carcass 2 is refused with CALIBRATION_INVALID before any
// motion, and the status says why.
TEST(FaultMatrixCalibration, ExpiryWhileRunningFinishesTheCarcassThenRefuses) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 2;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.faults.push_back(simulation::SimFault{"calibration_expires", app::Phase::CutRun, 1});
  simulation::SimCell sim(cfg, o);
  EXPECT_STREQ(sim.cell().calibration_status(), "valid");
  const auto r = sim.run();
  ASSERT_EQ(r.carcasses.size(), 1u) << "end " << r.end_state;
  EXPECT_TRUE(r.carcasses[0].completed);
  EXPECT_EQ(r.carcasses[0].cuts_done, 7);
  EXPECT_EQ(r.end_state, "Stopped");
  EXPECT_TRUE(sim.cell().alarms().active(app::AlarmCode::CalibrationInvalid));
  EXPECT_EQ(r.interlock_violations, 0u);
  app::StatusSnapshot st;
  app::fill_status(sim.cell(), "production", 0, st);
  EXPECT_NE(std::string(st.calibration).find("expired while running"), std::string::npos) << st.calibration;
  bool listed = false;
  for (std::uint32_t i = 0; i < st.alarm_count; ++i)
    listed = listed || std::string(st.alarms[i]) == "CALIBRATION_INVALID";
  EXPECT_TRUE(listed);
  EXPECT_FALSE(r.ok);
}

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
