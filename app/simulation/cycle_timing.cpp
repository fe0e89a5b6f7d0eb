#include "app/simulation/cycle_timing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "app/simulation/sim_cell.hpp"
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

namespace {

using app::Phase;

// The phase lane's segments of one carcass, from its clamp to its unclamp.
struct CarcassPhases {
  double start = -1, end = -1;  // Identify .. Unclamp's end
  double clamp = 0, scan_park = 0, plan = 0, park = 0, sterilise = 0, unclamp = 0, recover = 0;
  std::map<int, std::array<double, 3>> scans;               // pose: move, hold, acquire
  std::vector<std::pair<int, std::array<double, 4>>> cuts;  // cut id: transit, spin-up, run, spin-down
};

std::map<std::uint32_t, CarcassPhases> by_carcass(const std::vector<TimeSegment>& segs) {
  std::map<std::uint32_t, CarcassPhases> m;
  for (const auto& s : segs) {
    if (s.lane != Lane::Phase) continue;
    const auto ph = static_cast<Phase>(s.code);
    if (ph == Phase::None || ph == Phase::WaitCarcass || ph == Phase::Release) continue;
    if (ph == Phase::Identify) {
      // The id is taken in Identify: the new carcass's id shows from the next phase on.
      continue;
    }
    CarcassPhases& c = m[s.carcass];
    const double d = s.t1 - s.t0;
    if (c.start < 0 || s.t0 < c.start) c.start = s.t0;
    c.end = std::max(c.end, s.t1);
    auto cut_slot = [&](int idx) -> std::array<double, 4>& {
      if (c.cuts.empty() || c.cuts.back().first != idx) c.cuts.push_back({idx, {0, 0, 0, 0}});
      return c.cuts.back().second;
    };
    switch (ph) {
      case Phase::Clamp:
        c.clamp += d;
        break;
      case Phase::ScanMove:
        c.scans[s.index][0] += d;
        break;
      case Phase::ScanSettle:
        c.scans[s.index][1] += d;
        break;
      case Phase::ScanAcquire:
        c.scans[s.index][2] += d;
        break;
      case Phase::ScanPark:
        c.scan_park += d;
        break;
      case Phase::Plan:
        c.plan += d;
        break;
      case Phase::CutTransit:
        cut_slot(s.index)[0] += d;
        break;
      case Phase::CutSpinUp:
        cut_slot(s.index)[1] += d;
        break;
      case Phase::CutRun:
        cut_slot(s.index)[2] += d;
        break;
      case Phase::CutSpinDown:
        cut_slot(s.index)[3] += d;
        break;
      case Phase::CutterPark:
        c.park += d;
        break;
      case Phase::Sterilise:
        c.sterilise += d;
        break;
      case Phase::Unclamp:
        c.unclamp += d;
        break;
      case Phase::Recover:
        c.recover += d;
        break;
      default:
        break;
    }
  }
  return m;
}

struct Totals {
  double clamp = 0, scan_move = 0, scan_hold = 0, scan_acquire = 0, scan_park = 0, plan = 0, transit = 0, spin = 0,
         run = 0, park = 0, sterilise = 0, unclamp = 0, cycle = 0;
  int scans = 0, cuts = 0;
};

Totals totals(const CarcassPhases& c) {
  Totals t;
  t.clamp = c.clamp;
  for (const auto& [k, v] : c.scans) {
    t.scan_move += v[0];
    t.scan_hold += v[1];
    t.scan_acquire += v[2];
    ++t.scans;
  }
  t.scan_park = c.scan_park;
  t.plan = c.plan;
  for (const auto& [id, v] : c.cuts) {
    t.transit += v[0];
    t.spin += v[1] + v[3];
    t.run += v[2];
    ++t.cuts;
  }
  t.park = c.park;
  t.sterilise = c.sterilise;
  t.unclamp = c.unclamp;
  t.cycle = c.end - c.start;
  return t;
}

// Completed carcasses: those whose phases reached Unclamp's end with cuts.
bool complete(const CarcassPhases& c) { return c.unclamp > 0 && !c.cuts.empty(); }

}  // namespace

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

namespace {

const char* activity_colour(Lane lane, std::uint8_t code) {
  if (lane == Lane::Phase) {
    switch (static_cast<Phase>(code)) {
      case Phase::Clamp:
      case Phase::Unclamp:
        return "#9e9e9e";
      case Phase::ScanMove:
        return "#90caf9";
      case Phase::ScanSettle:
      case Phase::ScanAcquire:
        return "#1e88e5";
      case Phase::ScanPark:
        return "#bbdefb";
      case Phase::Plan:
        return "#ffd54f";
      case Phase::CutTransit:
        return "#ffab91";
      case Phase::CutSpinUp:
      case Phase::CutSpinDown:
        return "#ff7043";
      case Phase::CutRun:
        return "#d84315";
      case Phase::CutterPark:
        return "#ffccbc";
      case Phase::Sterilise:
        return "#66bb6a";
      default:
        return "#e0e0e0";
    }
  }
  switch (static_cast<Activity>(code)) {
    case Activity::JointMove:
      return lane == Lane::ScanRobot ? "#90caf9" : "#ffccbc";
    case Activity::ScanHold:
      return "#1e88e5";
    case Activity::Transit:
      return "#ffab91";
    case Activity::Cutting:
      return "#d84315";
    case Activity::Retract:
      return "#8d6e63";
    case Activity::Sterilise:
      return "#66bb6a";
    case Activity::ClampMoving:
      return "#bdbdbd";
    case Activity::Clamped:
      return "#616161";
    case Activity::CutterOn:
      return "#c62828";
    default:
      return "#e0e0e0";
  }
}

std::string label(const TimeSegment& s) {
  const char* name =
      s.lane == Lane::Phase ? app::to_string(static_cast<Phase>(s.code)) : to_string(static_cast<Activity>(s.code));
  char buf[64];
  if (s.lane == Lane::Phase && s.index >= 0) {
    std::snprintf(buf, sizeof buf, "%s %d", name, s.index);
  } else {
    std::snprintf(buf, sizeof buf, "%s", name);
  }
  return buf;
}

}  // namespace

std::string CycleTiming::timeline_svg(std::uint32_t carcass) const {
  const auto m = by_carcass(segments_);
  if (m.empty()) return "";
  if (carcass == 0 || m.find(carcass) == m.end()) {
    carcass = m.begin()->first;
    for (const auto& [id, c] : m)
      if (complete(c) && id != m.begin()->first) {
        carcass = id;
        break;
      }
  }
  const CarcassPhases& c = m.at(carcass);
  // The carcass's cycle and a margin either side (the neighbours' overlap shows).
  const double t0 = std::max(0.0, c.start - 3.0), t1 = c.end + 3.0;
  const double span = t1 - t0;
  const double left = 130, width = 1400, lane_h = 34, top = 50;
  const double px = width / span;
  const char* lane_names[kLaneCount] = {"cycle phase", "scanning robot", "cutting robot", "clamps", "cutter"};
  std::string o;
  char buf[512];
  const double h = top + kLaneCount * (lane_h + 10) + 60;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
                "font-size=\"11\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                left + width + 20, h);
  o += buf;
  const Totals tt = totals(c);
  std::snprintf(buf, sizeof buf,
                "<text x=\"10\" y=\"20\" font-size=\"14\">carcass %u: cycle %.1f s (scan %.1f s over %d poses, "
                "cuts %.1f s, sterilise %.1f s)</text>\n",
                carcass, tt.cycle, tt.scan_move + tt.scan_hold + tt.scan_acquire, tt.scans,
                tt.transit + tt.run + tt.spin, tt.sterilise);
  o += buf;
  for (int l = 0; l < kLaneCount; ++l) {
    const double y = top + l * (lane_h + 10);
    std::snprintf(buf, sizeof buf,
                  "<text x=\"10\" y=\"%.1f\">%s</text>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
                  "fill=\"#f5f5f5\"/>\n",
                  y + lane_h / 2 + 4, lane_names[l], left, y, width, lane_h);
    o += buf;
  }
  for (const auto& s : segments_) {
    if (s.t1 <= t0 || s.t0 >= t1) continue;
    if (s.lane == Lane::Phase && static_cast<Phase>(s.code) == Phase::None) continue;
    const double a = std::max(s.t0, t0), b = std::min(s.t1, t1);
    const double x = left + (a - t0) * px, w = std::max((b - a) * px, 0.5);
    const double y = top + static_cast<int>(s.lane) * (lane_h + 10);
    const std::string lb = label(s);
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%.2f\" y=\"%.1f\" width=\"%.2f\" height=\"%.1f\" fill=\"%s\"><title>carcass %u: %s, "
                  "%.2f s (%.2f-%.2f)</title></rect>\n",
                  x, y, w, lane_h, activity_colour(s.lane, s.code), s.carcass, lb.c_str(), s.t1 - s.t0, s.t0, s.t1);
    o += buf;
    if (w > 6.5 * static_cast<double>(lb.size())) {
      std::snprintf(buf, sizeof buf, "<text x=\"%.2f\" y=\"%.1f\" fill=\"black\">%s</text>\n", x + 2,
                    y + lane_h / 2 + 4, lb.c_str());
      o += buf;
    }
  }
  // Time axis: a tick every 5 s from the carcass's start.
  const double axis_y = top + kLaneCount * (lane_h + 10) + 5;
  for (double t = c.start; t <= t1; t += 5.0) {
    const double x = left + (t - t0) * px;
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\"/>\n<text x=\"%.1f\" "
                  "y=\"%.1f\" text-anchor=\"middle\">%.0f s</text>\n",
                  x, top - 5, x, axis_y, x, axis_y + 14, t - c.start);
    o += buf;
  }
  o += "</svg>\n";
  return o;
}

}  // namespace ovicut::simulation
