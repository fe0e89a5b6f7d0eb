// Mutation tests of the plant monitor: for every rule of spec cell.md's
// interlock table, a deliberately broken controller (app/safety)
// runs a simulated cycle and the monitor, which sees only the plant, must
// count the violation under that rule's name. A mutation that is not caught
// fails. Each run ends at the monitor's first violation (docs/cell.md,
// "Mutation tests", is this table).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "app/simulation/sim_cell.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {

struct Mutant {
  const char* name;  // test name
  sim::PlantRule rule;
  app::InterlockMutation m;
  const char* fault = "";  // a plant fault that gives the rule's cause
  app::Phase fault_phase = app::Phase::None;
  std::uint32_t carcasses = 1;
  bool calibrate = false;
  const char* what;  // for the table
};

app::InterlockMutation mutation(const char* rule, app::MutantAct act = app::MutantAct::None,
                                app::Phase at = app::Phase::None, std::uint32_t carcass = 1) {
  app::InterlockMutation m;
  m.rule = rule;
  m.act = act;
  m.at = at;
  m.carcass = carcass;
  return m;
}

std::vector<Mutant> mutants() {
  using A = app::MutantAct;
  using P = app::Phase;
  using R = sim::PlantRule;
  auto blind = [](app::InterlockMutation m, bool safety, bool links, bool clamps) {
    m.blind_safety = safety;
    m.blind_links = links;
    m.blind_clamps = clamps;
    return m;
  };
  return {
      {"I1_guard_ignored", R::I1, blind(mutation("I1"), true, false, false), "guard_open", P::ScanSettle, 1, false,
       "blind to E-stop and guard, I1 skipped; guard opens while scanning"},
      {"I2_cutter_robot_leaves_unclamped", R::I2, mutation("I2", A::CutRobotLeaves, P::Clamp), "", P::None, 1, false,
       "I2 skipped; cutting robot sent out of its safe zone while the clamps close"},
      {"I3_scanner_leaves_during_cut", R::I3, mutation("I3", A::ScanRobotLeaves, P::CutRun), "", P::None, 1, false,
       "I3 skipped; scanning robot sent to a scan pose during a cut"},
      {"I4_clamps_open_during_cut", R::I4, mutation("I4", A::ClampsOpen, P::CutRun), "", P::None, 1, false,
       "I4 skipped; clamps commanded open during a cut"},
      {"I5_both_solenoids", R::I5, mutation("I5", A::BothSolenoids, P::Clamp), "", P::None, 1, false,
       "I5 skipped; both solenoids of clamp 1 on for one period"},
      {"I6_robot_heartbeat_ignored", R::I6, blind(mutation("I6"), false, true, false), "cut_robot.heartbeat_stops",
       P::CutRun, 1, false, "blind to link loss, I6 skipped; cutting robot silent during a cut"},
      {"I6_terminal_loss_ignored", R::I6, blind(mutation("I6"), true, true, true), "connection_drop", P::CutRun, 1,
       false,
       "blind to link loss (cuts on with the last inputs it had), I6 skipped; valve terminal unreachable during a cut"},
      {"I7_pressure_loss_ignored", R::I7, blind(mutation("I7"), false, false, true), "pressure_loss", P::CutRun, 1,
       false, "blind to clamp pressure, supply and switches, I7 skipped; clamp pressure lost during a cut"},
      {"I8_cut_without_scan", R::I8, mutation("I8", A::CutWithoutScan, P::ScanMove, 2), "", P::None, 2, false,
       "I8 skipped; carcass 2 cut from carcass 1's scans"},
      {"I9_cutter_on_parked", R::I9, mutation("I9", A::CutterOn, P::Plan), "", P::None, 1, false,
       "I9 skipped; cutter on while planning (cutting robot parked)"},
      {"C1_cutter_on_in_calibration", R::C1, mutation("C1", A::CutterOn), "", P::None, 0, true,
       "C1 skipped; cutter on in calibration"},
  };
}

class Mutation : public ::testing::TestWithParam<Mutant> {};

TEST_P(Mutation, IsCaughtAndNamed) {
  const Mutant& t = GetParam();
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = t.carcasses;
  o.calibrate = t.calibrate;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = std::getenv("OVICUT_MUTATION_PROGRESS") != nullptr;
  o.mutation = &t.m;
  o.stop_on_violation = true;
  o.max_sim_s_per_carcass = 300;
  if (*t.fault != '\0') o.faults.push_back(simulation::SimFault{t.fault, t.fault_phase, 1});
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  const auto caught = r.violations_by_rule[sim::index(t.rule)];
  std::string first = r.violations.empty() ? "(none)" : r.violations[0];
  // The table row of docs/cell.md.
  std::printf("| %s | %s | %s | %s |\n", sim::to_string(t.rule), t.what, caught > 0 ? "yes" : "NO", first.c_str());
  EXPECT_GT(caught, 0u) << "the plant monitor missed the broken " << sim::to_string(t.rule) << "; first: " << first;
}

std::string name(const ::testing::TestParamInfo<Mutant>& i) { return i.param.name; }

INSTANTIATE_TEST_SUITE_P(EveryRule, Mutation, ::testing::ValuesIn(mutants()), name);

// Retract before park: the operator stops the cell in the middle of a cut,
// then resets it. The cutting robot must leave the carcass by a Retract before
// its park; the mutant parks straight away and the monitor names RT.
simulation::SimRunResult stop_mid_cut_then_reset(const app::InterlockMutation* m) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = std::getenv("OVICUT_MUTATION_PROGRESS") != nullptr;
  o.mutation = m;
  o.stop_on_violation = m != nullptr;
  o.max_sim_s_per_carcass = 110;  // the first cut starts at about 70 s
  bool stopped = false;
  int stage = 0;  // 0 cutting, 1 stopped mid-cut, 2 reset, 3 parked and stopped again (the run ends)
  o.on_step = [&](simulation::SimCell& s) {
    app::Cell& c = s.cell();
    if (stage == 0 && c.phase() == app::Phase::CutRun && c.cut_link().status().moving &&
        c.cut_link().status().path_progress >= 3) {
      stopped = c.command(app::Command::Stop);
      stage = stopped ? 1 : 0;
    } else if (stage == 1 && c.state() == app::State::Stopped) {
      stage = c.command(app::Command::Reset) ? 2 : 1;
    } else if (stage == 2 && c.state() == app::State::Idle) {
      stage = c.command(app::Command::Stop) ? 3 : 2;
    }
  };
  simulation::SimCell sim(cfg, o);
  auto r = sim.run();
  EXPECT_TRUE(stopped) << "the cut never started";
  return r;
}

TEST(RetractBeforePark, AStoppedCutLeavesTheCarcassFirst) {
  const auto r = stop_mid_cut_then_reset(nullptr);
  EXPECT_EQ(r.violations_by_rule[sim::index(sim::PlantRule::RT)], 0u) << (r.violations.empty() ? "" : r.violations[0]);
  EXPECT_EQ(r.interlock_violations, 0u) << (r.violations.empty() ? "" : r.violations[0]);
  EXPECT_EQ(r.cut_retracts, 1u);
  EXPECT_EQ(r.end_state, "Stopped");  // parked, Idle, then stopped by the test
}

TEST(RetractBeforePark, AParkWithoutRetractIsCaught) {
  app::InterlockMutation m;
  m.rule = "RT";
  const auto r = stop_mid_cut_then_reset(&m);
  const auto caught = r.violations_by_rule[sim::index(sim::PlantRule::RT)];
  std::printf("| RT | no Retract: a cut stopped mid-way is parked at once | %s | %s |\n", caught > 0 ? "yes" : "NO",
              r.violations.empty() ? "(none)" : r.violations[0].c_str());
  EXPECT_GT(caught, 0u);
}

// Every rule of the table has a mutant (RT's is RetractBeforePark above).
TEST(MutationTable, CoversEveryRule) {
  std::array<bool, sim::kPlantRuleCount> seen{};
  seen[sim::index(sim::PlantRule::RT)] = true;
  for (const auto& m : mutants()) seen[sim::index(m.rule)] = true;
  for (std::size_t i = 0; i < sim::kPlantRuleCount; ++i) EXPECT_TRUE(seen[i]) << sim::kPlantRuleNames[i];
}

}  // namespace
