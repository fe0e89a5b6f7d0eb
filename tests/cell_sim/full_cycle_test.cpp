// Whole carcass cycles on simulated hardware, watched by the interlock
// monitor: clamp, 25 scans, plan, seven cuts, park, sterilise, unclamp, and
// the next carcass; the report, the journal and the plan files checked.
#include <fstream>
#include <sstream>

#include "sim_fixture.hpp"

using namespace ovicut;

namespace {
int count_phase(const std::vector<app::JournalRecord>& recs, const char* name) {
  int n = 0;
  for (const auto& r : recs) n += (r.type == app::RecordType::Phase && std::string(r.text) == name) ? 1 : 0;
  return n;
}

int count_type(const std::vector<app::JournalRecord>& recs, app::RecordType t) {
  int n = 0;
  for (const auto& r : recs) n += r.type == t ? 1 : 0;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST(FullCycle, InProcessThreeCarcassesCompleteWithSevenCutsEach) {
  const auto cfg = config::load_embedded_sim();
  const auto dir = test::scratch_dir("cycle");
  simulation::SimRunOptions o;
  o.carcasses = 3;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.out_dir = dir;
  o.journal = dir + "/j.journal";
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.interlock_violations, 0u) << (r.violations.empty() ? "" : r.violations[0]);
  ASSERT_EQ(r.carcasses.size(), 3u) << "end state " << r.end_state;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& c = r.carcasses[i];
    SCOPED_TRACE("carcass " + std::to_string(c.id));
    EXPECT_EQ(c.id, i + 1);
    EXPECT_TRUE(c.completed);
    EXPECT_EQ(c.cuts_done, 7);
    EXPECT_EQ(c.alarm_count, 0);
    // the scans held 2 s each and the steriliser's dwell bound a cycle from below.
    EXPECT_GT(c.cycle_time_s, static_cast<double>(cfg.scan.poses.size()) * 2.0 + cfg.cutter.steriliser_dwell_s);
    EXPECT_LT(c.cycle_time_s, 600.0);
    const std::string base = dir + "/carcass-" + std::to_string(c.id) + ".plan";
    const std::string json = slurp(base + ".json");
    EXPECT_NE(json.find("\"cuts\""), std::string::npos) << base << ".json";
    EXPECT_NE(slurp(base + ".svg").find("<svg"), std::string::npos) << base << ".svg";
    EXPECT_NE(slurp(base + ".mod").find("MODULE"), std::string::npos) << base << ".mod";
  }
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.end_state, "Stopped");  // the operator stops the line after the last carcass
  EXPECT_TRUE(std::filesystem::exists(dir + "/calib.json"));
  const auto recs = test::read_records(o.journal);
  test::expect_complete_journal(recs);
  EXPECT_EQ(count_type(recs, app::RecordType::CarcassStart), 3);
  EXPECT_EQ(count_phase(recs, "clamp"), 3);
  EXPECT_EQ(count_phase(recs, "scan_acquire"), 75);
  EXPECT_EQ(count_phase(recs, "plan"), 3);
  EXPECT_EQ(count_phase(recs, "cut_run"), 21);
  EXPECT_EQ(count_type(recs, app::RecordType::CutDone), 21);
  EXPECT_EQ(count_phase(recs, "sterilise"), 3);
  EXPECT_EQ(count_phase(recs, "unclamp"), 3);
  // The line stopped: cutter off, both robots parked, the clamps open.
  EXPECT_FALSE(sim.cell().cutter_commanded());
  EXPECT_FALSE(sim.cell().clamps().all_closed());
}

TEST(FullCycle, OverModbusTcpOneCarcassCompletes) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = simulation::SimValveTerminal::Tcp;  // a real libmodbus server on 127.0.0.1
  o.progress = false;
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.interlock_violations, 0u) << (r.violations.empty() ? "" : r.violations[0]);
  ASSERT_EQ(r.carcasses.size(), 1u) << r.end_state;
  EXPECT_TRUE(r.carcasses[0].completed);
  EXPECT_EQ(r.carcasses[0].cuts_done, 7);
  EXPECT_TRUE(r.ok);
}

// A refused plan holds the cell with the clamps closed and the cutter off.
TEST(FullCycle, RefusedPlanHoldsSafely) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.faults.push_back(simulation::SimFault{"plan_rejected", app::Phase::Clamp, 1});
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.interlock_violations, 0u);
  ASSERT_EQ(r.carcasses.size(), 1u);
  EXPECT_FALSE(r.carcasses[0].completed);
  EXPECT_EQ(r.carcasses[0].cuts_done, 0);
  ASSERT_GE(r.carcasses[0].alarm_count, 1);
  EXPECT_EQ(r.carcasses[0].alarms[0], app::AlarmCode::PlanRejected);
  EXPECT_EQ(r.end_state, "Held");
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(sim.cell().cutter_commanded());
  EXPECT_TRUE(sim.cell().clamps().all_closed());
}
