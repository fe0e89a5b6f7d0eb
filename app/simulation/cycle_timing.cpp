#include "app/simulation/cycle_timing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "app/simulation/sim_cell.hpp"
#include "app/simulation/cycle_phases.hpp"
#include "sim/robot/robot_simulator.hpp"

namespace ovicut::simulation {

const char* to_string(Activity a) {
  switch (a) {
    case Activity::Idle:
      return "idle";
    case Activity::JointMove:
      return "move";
    case Activity::ScanHold:
      return "scan";
    case Activity::Transit:
      return "transit";
    case Activity::Cutting:
      return "cut";
    case Activity::Retract:
      return "retract";
    case Activity::Sterilise:
      return "sterilise";
    case Activity::ClampMoving:
      return "clamps moving";
    case Activity::Clamped:
      return "clamped";
    case Activity::CutterOn:
      return "cutter on";
  }
  return "?";
}

CycleTiming::CycleTiming() { segments_.reserve(1 << 14); }

void CycleTiming::update(Lane lane, std::uint8_t code, std::uint32_t carcass, int index, double t) {
  Open& o = open_[static_cast<int>(lane)];
  if (o.active && o.code == code && o.index == index) return;
  if (o.active && o.code != 0) segments_.push_back({lane, o.code, o.carcass, o.index, o.t0, t});
  o = Open{code, carcass, index, t, true};
}

void CycleTiming::sample(SimCell& sim) {
  const app::Cell& cell = sim.cell();
  const double t = hal::ns_to_s(sim.now());
  t_ = t;
  const std::uint32_t id = cell.carcass_id();
  const app::Phase ph = cell.phase();
  const bool phase_has_index = ph == app::Phase::ScanMove || ph == app::Phase::ScanSettle ||
                               ph == app::Phase::ScanAcquire || ph == app::Phase::CutTransit ||
                               ph == app::Phase::CutSpinUp || ph == app::Phase::CutRun || ph == app::Phase::CutSpinDown;
  update(Lane::Phase, static_cast<std::uint8_t>(ph), id, phase_has_index ? cell.phase_index() : -1, t);

  const sim::RobotSimulator& sr = sim.scan_robot();
  Activity scan = Activity::Idle;
  if (sr.moving()) {
    scan = Activity::JointMove;
  } else if (ph == app::Phase::ScanSettle || ph == app::Phase::ScanAcquire) {
    scan = Activity::ScanHold;
  }
  update(Lane::ScanRobot, static_cast<std::uint8_t>(scan), id, -1, t);

  const sim::RobotSimulator& cr = sim.cut_robot();
  Activity cut = Activity::Idle;
  const auto dwell = static_cast<std::uint64_t>(cr.dwell_ns());
  if (cr.retracting()) {
    cut = Activity::Retract;
  } else if (cr.on_path() && cr.progress() >= 1) {
    cut = cr.path_id() % 2 == 1 ? Activity::Cutting : Activity::Transit;
  } else if (cr.moving()) {
    cut = Activity::JointMove;
  } else if (dwell != last_dwell_ns_) {
    cut = Activity::Sterilise;
  }
  last_dwell_ns_ = dwell;
  update(Lane::CutRobot, static_cast<std::uint8_t>(cut), id, -1, t);

  const auto& clamps = cell.clamps();
  const Activity cl =
      clamps.all_closed() ? Activity::Clamped : (clamps.all_open() ? Activity::Idle : Activity::ClampMoving);
  update(Lane::Clamps, static_cast<std::uint8_t>(cl), id, -1, t);
  update(Lane::Cutter, static_cast<std::uint8_t>(cell.safety().cutter_running() ? Activity::CutterOn : Activity::Idle),
         id, -1, t);
}

void CycleTiming::finish(double t_s) {
  for (int l = 0; l < kLaneCount; ++l) {
    Open& o = open_[l];
    if (o.active && o.code != 0) segments_.push_back({static_cast<Lane>(l), o.code, o.carcass, o.index, o.t0, t_s});
    o = Open{};
  }
}

using namespace cycle_phases;

nlohmann::json CycleTiming::report() const {
  const auto m = by_carcass(segments_);
  nlohmann::json carcasses = nlohmann::json::array();
  double first_start = -1, last_end = -1;
  int n = 0;
  for (const auto& [id, c] : m) {
    nlohmann::json scans = nlohmann::json::array();
    for (const auto& [k, v] : c.scans)
      scans.push_back({{"pose", k}, {"move_s", v[0]}, {"hold_s", v[1]}, {"acquire_s", v[2]}});
    nlohmann::json cuts = nlohmann::json::array();
    for (const auto& [cid, v] : c.cuts)
      cuts.push_back({{"cut", cid}, {"transit_s", v[0]}, {"spin_up_s", v[1]}, {"run_s", v[2]}, {"spin_down_s", v[3]}});
    const Totals t = totals(c);
    carcasses.push_back({{"id", id},
                         {"start_s", c.start},
                         {"end_s", c.end},
                         {"cycle_s", t.cycle},
                         {"clamp_s", c.clamp},
                         {"scans", scans},
                         {"scan_park_s", c.scan_park},
                         {"plan_ready_s", c.plan},
                         {"cuts", cuts},
                         {"transits_s", t.transit},
                         {"park_s", c.park},
                         {"sterilise_s", c.sterilise},
                         {"unclamp_s", c.unclamp},
                         {"recover_s", c.recover}});
    if (!complete(c)) continue;
    ++n;
    if (first_start < 0) first_start = c.start;
    last_end = c.end;
  }
  nlohmann::json j;
  j["carcasses"] = carcasses;
  const double span = last_end - first_start;
  j["completed"] = n;
  j["carcasses_per_hour"] = n > 0 && span > 0 ? 3600.0 * n / span : 0.0;
  j["mean_period_s"] = n > 0 ? span / n : 0.0;
  return j;
}

std::string CycleTiming::summary() const {
  const auto m = by_carcass(segments_);
  Totals sum;
  int n = 0;
  double first_start = -1, last_end = -1;
  for (const auto& [id, c] : m) {
    if (!complete(c)) continue;
    const Totals t = totals(c);
    sum.clamp += t.clamp;
    sum.scan_move += t.scan_move;
    sum.scan_hold += t.scan_hold;
    sum.scan_acquire += t.scan_acquire;
    sum.scan_park += t.scan_park;
    sum.plan += t.plan;
    sum.transit += t.transit;
    sum.spin += t.spin;
    sum.run += t.run;
    sum.park += t.park;
    sum.sterilise += t.sterilise;
    sum.unclamp += t.unclamp;
    sum.cycle += t.cycle;
    sum.scans += t.scans;
    sum.cuts += t.cuts;
    ++n;
    if (first_start < 0) first_start = c.start;
    last_end = c.end;
  }
  if (n == 0) return "  phases: no completed carcass\n";
  const double k = 1.0 / n;
  char buf[1024];
  const double span = last_end - first_start;
  std::snprintf(buf, sizeof buf,
                "  phases (mean of %d carcasses, s): clamp %.2f | scan %.2f (%d poses: move %.2f, hold %.2f, "
                "acquire %.2f) | scan park %.2f | plan ready %.2f | cuts %.2f (%d: transit %.2f, run %.2f, spin "
                "up/down %.2f) | park %.2f | sterilise %.2f | unclamp %.2f | cycle %.2f\n"
                "  throughput: %.1f carcasses per hour (a carcass every %.1f s, the hook's change included)\n",
                n, sum.clamp * k, (sum.scan_move + sum.scan_hold + sum.scan_acquire) * k, sum.scans / n,
                sum.scan_move * k, sum.scan_hold * k, sum.scan_acquire * k, sum.scan_park * k, sum.plan * k,
                (sum.transit + sum.run + sum.spin) * k, sum.cuts / n, sum.transit * k, sum.run * k, sum.spin * k,
                sum.park * k, sum.sterilise * k, sum.unclamp * k, sum.cycle * k, span > 0 ? 3600.0 * n / span : 0.0,
                span / n);
  return buf;
}

}  // namespace ovicut::simulation
