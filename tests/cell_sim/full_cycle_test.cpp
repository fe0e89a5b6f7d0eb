// Carcass cycles on simulated hardware, watched by the interlock monitor.
// Until the planner reaches every simulated carcass (issue 5: the plans are
// refused as unreachable for the cutting robot), a cycle runs through clamping
// and all 25 scans to the plan and then holds with PLAN_REJECTED; these tests
// check that part, and that the refusal holds the cell safely.
#include "sim_fixture.hpp"

using namespace ovicut;

namespace {
int count_phase(const std::vector<app::JournalRecord>& recs, const char* name) {
  int n = 0;
  for (const auto& r : recs) n += (r.type == app::RecordType::Phase && std::string(r.text) == name) ? 1 : 0;
  return n;
}
}  // namespace

TEST(CycleToPlan, InProcessScansAllPosesThenHoldsOnARefusedPlan) {
  const auto cfg = config::load_embedded_sim();
  const auto dir = test::scratch_dir("cycle");
  cli::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = cli::SimValveTerminal::InProcess;
  o.progress = false;
  o.out_dir = dir;
  o.journal = dir + "/j.journal";
  cli::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.interlock_violations, 0u) << (r.violations.empty() ? "" : r.violations[0]);
  ASSERT_EQ(r.carcasses.size(), 1u) << "end state " << r.end_state;
  const auto& c = r.carcasses[0];
  EXPECT_EQ(c.id, 1u);
  EXPECT_EQ(c.cuts_done, 0);
  EXPECT_FALSE(c.completed);
  ASSERT_GE(c.alarm_count, 1);
  EXPECT_EQ(c.alarms[0], app::AlarmCode::PlanRejected);
  EXPECT_EQ(r.end_state, "Held");
  // 25 scans held 2 s each bound the time to the plan from below.
  EXPECT_GT(c.cycle_time_s, 50.0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/calib.json"));
  const auto recs = test::read_records(o.journal);
  test::expect_complete_journal(recs);
  EXPECT_EQ(count_phase(recs, "scan_acquire"), 25);
  EXPECT_EQ(count_phase(recs, "clamp"), 1);
  EXPECT_EQ(count_phase(recs, "plan"), 1);
  EXPECT_EQ(count_phase(recs, "cut_run"), 0);
  // Held with the clamps closed and the cutter off: the carcass stays safe.
  EXPECT_FALSE(sim.cell().cutter_commanded());
  EXPECT_TRUE(sim.cell().clamps().all_closed());
}

TEST(CycleToPlan, OverModbusTcp) {
  const auto cfg = config::load_embedded_sim();
  cli::SimRunOptions o;
  o.carcasses = 1;
  o.valve_terminal = cli::SimValveTerminal::Tcp;  // a real libmodbus server on 127.0.0.1
  o.progress = false;
  cli::SimCell sim(cfg, o);
  const auto r = sim.run();
  EXPECT_EQ(r.interlock_violations, 0u) << (r.violations.empty() ? "" : r.violations[0]);
  ASSERT_EQ(r.carcasses.size(), 1u) << r.end_state;
  EXPECT_EQ(r.carcasses[0].alarms[0], app::AlarmCode::PlanRejected);
  EXPECT_EQ(r.end_state, "Held");
}
