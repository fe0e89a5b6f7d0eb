// ovicut sim's phase times and timeline (app/simulation/cycle_timing.*): on
// two simulated carcasses the phases add up to each carcass's cycle, every
// scan holds the configured time, seven cuts with their transits, the
// carcasses per hour follow from the run, and the SVG has its lanes.
#include <gtest/gtest.h>

#include <cmath>

#include "app/simulation/cycle_timing.hpp"
#include "sim_fixture.hpp"

namespace ovicut {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(CycleTiming, PhasesAddUpToTheCycleAndTheTimelineDrawsEveryLane) {
  const auto cfg = config::load_embedded_sim();
  simulation::SimRunOptions o;
  o.carcasses = 2;
  o.valve_terminal = simulation::SimValveTerminal::InProcess;
  o.progress = false;
  simulation::CycleTiming timing;
  o.on_step = [&](simulation::SimCell& s) { timing.sample(s); };
  simulation::SimCell sim(cfg, o);
  const auto r = sim.run();
  timing.finish(hal::ns_to_s(sim.now()));
  ASSERT_TRUE(r.ok) << r.end_state;
  const auto j = timing.report();
  ASSERT_EQ(j["completed"].get<int>(), 2);
  const auto& cs = j["carcasses"];
  ASSERT_EQ(cs.size(), 2u);
  const double period = cfg.timing.control_period_ms * 1e-3;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& c = cs[i];
    SCOPED_TRACE("carcass " + std::to_string(i));
    EXPECT_EQ(c["id"].get<std::uint32_t>(), r.carcasses[i].id);
    // The cell's own cycle time (Identify to the clamps open) within a period or two.
    EXPECT_NEAR(c["cycle_s"].get<double>(), r.carcasses[i].cycle_time_s, 2 * period);
    ASSERT_EQ(c["scans"].size(), cfg.scan.poses.size());
    double sum = c["clamp_s"].get<double>() + c["scan_park_s"].get<double>() + c["plan_ready_s"].get<double>() +
                 c["park_s"].get<double>() + c["sterilise_s"].get<double>() + c["unclamp_s"].get<double>();
    for (const auto& s : c["scans"]) {
      EXPECT_GE(s["hold_s"].get<double>(), cfg.scan.hold_s - 1e-9);
      EXPECT_LE(s["hold_s"].get<double>(), cfg.scan.hold_s + 2 * period);
      EXPECT_GT(s["move_s"].get<double>(), 0.0);
      sum += s["move_s"].get<double>() + s["hold_s"].get<double>() + s["acquire_s"].get<double>();
    }
    ASSERT_EQ(c["cuts"].size(), 7u);
    double transits = 0;
    for (const auto& k : c["cuts"]) {
      EXPECT_GT(k["transit_s"].get<double>(), 0.0);
      EXPECT_GT(k["run_s"].get<double>(), 0.0);
      transits += k["transit_s"].get<double>();
      sum += k["transit_s"].get<double>() + k["spin_up_s"].get<double>() + k["run_s"].get<double>() +
             k["spin_down_s"].get<double>();
    }
    EXPECT_NEAR(c["transits_s"].get<double>(), transits, 1e-9);
    // Nothing unaccounted for: the phases tile the cycle.
    EXPECT_NEAR(sum, c["cycle_s"].get<double>(), 1e-6);
  }
  // The blade's dwell (the cutting robot's lane) lasts the configured time
  // and overlaps the next carcass: it ends after that carcass's clamp began.
  for (std::size_t i = 0; i < 2; ++i) {
    double dwell = 0, dwell_end = 0;
    for (const auto& s : timing.segments()) {
      if (s.lane != simulation::Lane::CutRobot || s.carcass != r.carcasses[i].id ||
          s.code != static_cast<std::uint8_t>(simulation::Activity::Sterilise))
        continue;
      dwell += s.t1 - s.t0;
      dwell_end = std::max(dwell_end, s.t1);
    }
    EXPECT_GE(dwell, cfg.cutter.steriliser_dwell_s - period) << "carcass " << i;
    if (i == 0) {
      EXPECT_GT(dwell_end, cs[1]["start_s"].get<double>() + cs[1]["clamp_s"].get<double>());
    }
  }
  const double span = cs[1]["end_s"].get<double>() - cs[0]["start_s"].get<double>();
  EXPECT_NEAR(j["carcasses_per_hour"].get<double>(), 3600.0 * 2 / span, 1e-9);

  const std::string svg = timing.timeline_svg();
  ASSERT_EQ(svg.rfind("<svg", 0), 0u);
  for (const char* lane : {"cycle phase", "scanning robot", "cutting robot", "clamps", "cutter"})
    EXPECT_NE(svg.find(lane), std::string::npos) << lane;
  // The second carcass is drawn: its 25 scan holds and 7 cuts at the plant.
  const std::string id = std::to_string(r.carcasses[1].id);
  EXPECT_EQ(count(svg, "carcass " + id + ": scan,"), cfg.scan.poses.size());
  EXPECT_EQ(count(svg, "carcass " + id + ": cut,"), 7u);
  EXPECT_EQ(count(svg, "carcass " + id + ": cutter on,"), 7u);
  EXPECT_NE(svg.find("carcass " + id + ": sterilise,"), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

}  // namespace
}  // namespace ovicut
