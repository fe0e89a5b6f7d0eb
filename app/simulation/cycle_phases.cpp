#include "app/simulation/cycle_phases.hpp"

#include "app/cell/phases.hpp"

namespace ovicut::simulation::cycle_phases {

using app::Phase;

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

bool complete(const CarcassPhases& c) { return c.unclamp > 0 && !c.cuts.empty(); }

}  // namespace ovicut::simulation::cycle_phases
