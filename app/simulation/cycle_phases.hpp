#pragma once
// One carcass's phase times, cut out of the cycle's time segments
// (cycle_timing.hpp): shared by the report, the summary and the timeline.
#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "app/simulation/cycle_timing.hpp"

namespace ovicut::simulation::cycle_phases {

// The phase lane's segments of one carcass, from its clamp to its unclamp.
struct CarcassPhases {
  double start = -1, end = -1;  // Identify .. Unclamp's end
  double clamp = 0, scan_park = 0, plan = 0, park = 0, sterilise = 0, unclamp = 0, recover = 0;
  std::map<int, std::array<double, 3>> scans;               // pose: move, hold, acquire
  std::vector<std::pair<int, std::array<double, 4>>> cuts;  // cut id: transit, spin-up, run, spin-down
};

std::map<std::uint32_t, CarcassPhases> by_carcass(const std::vector<TimeSegment>& segs);

// A carcass's phase times summed (the report's and the summary's figures).
struct Totals {
  double clamp = 0, scan_move = 0, scan_hold = 0, scan_acquire = 0, scan_park = 0, plan = 0, transit = 0, spin = 0,
         run = 0, park = 0, sterilise = 0, unclamp = 0, cycle = 0;
  int scans = 0, cuts = 0;
};

Totals totals(const CarcassPhases& c);

// Completed carcasses: those whose phases reached Unclamp's end with cuts.
bool complete(const CarcassPhases& c);

}  // namespace ovicut::simulation::cycle_phases
