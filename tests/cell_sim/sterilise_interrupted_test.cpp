// A Hold during the blade's sterilising dwell: the dwell the robot had begun
// does not count (Cell::stop_motion), so before the next cut the cell has the
// blade sterilised again, for the whole configured dwell, after the cell was
// released. Watched at the plant: the cutting robot simulator's dwell time,
// not the controller's flags. Two moments:
// - carcass 1's dwell still runs beside carcass 2's clamping: the recovery
//   goes straight to carcass 2's scans and cuts, and only the cell's own
//   rule (blade_ready) can start a new dwell;
// - carcass 1 is held after its last cut, before its clamps opened: the
//   recovery parks, sterilises and unclamps it without scanning it again.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <vector>

#include "app/simulation/sim_cell.hpp"
#include "config/loader.hpp"
#include "sim/robot/robot_simulator.hpp"

using namespace ovicut;

namespace {

struct DwellEpisode {
  hal::Nanos start = 0, length = 0;
};

struct HeldRun {
  simulation::SimRunResult result;
  bool done = false, second_carcass_moved = false;
  std::uint32_t completed = 0;
  hal::Nanos hold_at = -1, unhold_at = -1;
  std::vector<DwellEpisode> before_second_carcass;  // the dwells that ended before carcass 2's first move
  int scans_of_first_after_release = 0;             // scan phases of carcass 1 after the Unhold
};

// Two carcasses; the operator holds once when hold_now(cell, how long the
// robot has dwelt so far) first holds, unholds 1 s after Held, and the run ends after carcass 2.
HeldRun run_with_hold(const std::function<bool(const app::Cell&, hal::Nanos dwelt)>& hold_now) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 2;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  o.external_operator = true;
  std::atomic<bool> stop{false};
  o.stop = &stop;
  HeldRun h;
  enum class Step { Reset, Start, WaitHold, Holding, Running } step = Step::Reset;
  hal::Nanos last_total = 0;
  DwellEpisode open;  // the dwell going on now (length 0: none)
  std::vector<DwellEpisode> done;
  app::Phase last_phase = app::Phase::None;
  std::uint64_t steps = 0;
  o.on_step = [&](simulation::SimCell& s) {
    app::Cell& c = s.cell();
    const auto& robot = s.cut_robot();
    const hal::Nanos total = robot.dwell_ns();  // grows only while the robot dwells
    if (total > last_total) {
      if (open.length == 0) open.start = s.now();
      open.length += total - last_total;
    } else if (open.length > 0) {
      done.push_back(open);
      open = DwellEpisode{};
    }
    last_total = total;
    if (++steps > 1'000'000) stop.store(true);  // bounded: ~67 min of simulated 4 ms cycles
    switch (step) {
      case Step::Reset:
        if (c.state() == app::State::Stopped && c.command(app::Command::Reset)) step = Step::Start;
        break;
      case Step::Start:
        if (c.state() == app::State::Idle && c.command(app::Command::Start)) step = Step::WaitHold;
        break;
      case Step::WaitHold:
        if (c.state() == app::State::Execute && hold_now(c, open.length) && c.command(app::Command::Hold)) {
          h.hold_at = s.now();
          step = Step::Holding;
        }
        break;
      case Step::Holding:
        if (c.state() == app::State::Held && s.now() - h.hold_at > hal::ms_to_ns(1000) &&
            c.command(app::Command::Unhold)) {
          h.unhold_at = s.now();
          step = Step::Running;
        }
        break;
      case Step::Running:
        if (c.carcass_id() == 1 && c.phase() == app::Phase::ScanMove && last_phase != app::Phase::ScanMove)
          ++h.scans_of_first_after_release;
        if (!h.second_carcass_moved && c.carcass_id() == 2 && robot.on_path()) {
          h.second_carcass_moved = true;
          h.before_second_carcass = done;
        }
        if (c.carcasses_completed() + c.carcasses_aborted() >= 2) {
          h.done = true;
          stop.store(true);
        }
        break;
    }
    last_phase = c.phase();
  };
  simulation::SimCell sim(cfg, o);
  h.result = sim.run();
  h.completed = sim.cell().carcasses_completed();
  return h;
}

void expect_whole_dwell_after_release(const HeldRun& h) {
  const auto cfg = config::load_embedded_sim();
  const auto dwell = static_cast<hal::Nanos>(cfg.cutter.steriliser_dwell_s * 1e9);
  const hal::Nanos period = hal::ms_to_ns(cfg.timing.control_period_ms);
  ASSERT_TRUE(h.done) << "ended in " << h.result.end_state;
  EXPECT_EQ(h.result.interlock_violations, 0u) << (h.result.violations.empty() ? "" : h.result.violations[0]);
  EXPECT_EQ(h.completed, 2u);
  ASSERT_TRUE(h.second_carcass_moved);
  // The held dwell was cut short at the plant (the robot stops on Hold).
  bool interrupted = false;
  for (const auto& e : h.before_second_carcass)
    interrupted = interrupted || (e.start < h.hold_at && e.length < dwell - period);
  std::string seen;
  for (const auto& e : h.before_second_carcass)
    seen += " [" + std::to_string(hal::ns_to_s(e.start)) + " s, " + std::to_string(hal::ns_to_s(e.length)) + " s]";
  EXPECT_TRUE(interrupted) << "no dwell was running when the operator held at " << hal::ns_to_s(h.hold_at)
                           << " s; dwells:" << seen;
  // The last dwell before carcass 2's first move began after the release and
  // lasted the whole configured time.
  ASSERT_FALSE(h.before_second_carcass.empty());
  const DwellEpisode last = h.before_second_carcass.back();
  EXPECT_GE(last.start, h.unhold_at) << "carcass 2 was cut with the blade of the interrupted dwell";
  EXPECT_GE(last.length, dwell - period) << "the dwell before carcass 2 was not the whole configured time";
}

TEST(Sterilise, AnInterruptedDwellIsDoneAgainInFullBeforeTheNextCarcass) {
  // Carcass 2 has come while carcass 1's dwell runs on.
  const HeldRun h =
      run_with_hold([](const app::Cell& c, hal::Nanos dwelt) { return c.carcass_id() == 2 && dwelt > 0; });
  expect_whole_dwell_after_release(h);
}

TEST(Sterilise, HeldAfterTheLastCutTheCarcassIsReleasedWithoutAnotherScan) {
  // Carcass 1 cut seven times, its dwell 0.1 s along, the clamps not yet open.
  const HeldRun h = run_with_hold([](const app::Cell& c, hal::Nanos dwelt) {
    return c.carcass_id() == 1 && c.cuts_done() == 7 && dwelt > hal::ms_to_ns(100) &&
           (c.phase() == app::Phase::Sterilise || c.phase() == app::Phase::Unclamp);
  });
  expect_whole_dwell_after_release(h);
  EXPECT_EQ(h.scans_of_first_after_release, 0) << "a cut carcass was scanned again";
}

}  // namespace
