#include "sim/scan_design/set_cover.hpp"

#include <algorithm>
#include <cstddef>

namespace ovicut::sim {

CoverResult greedy_multicover(const std::vector<std::vector<std::size_t>>& sets, const std::vector<int>& demand,
                              std::size_t min_gain) {
  std::vector<int> need = demand;
  std::vector<bool> taken(sets.size(), false);
  CoverResult r;
  for (;;) {
    std::size_t best = sets.size(), best_gain = 0;
    for (std::size_t s = 0; s < sets.size(); ++s) {
      if (taken[s]) continue;
      std::size_t gain = 0;
      for (std::size_t e : sets[s])
        if (need[e] > 0) ++gain;
      if (gain > best_gain) best = s, best_gain = gain;
    }
    if (best == sets.size() || best_gain < min_gain) break;
    taken[best] = true;
    r.chosen.push_back(best);
    r.gain.push_back(best_gain);
    for (std::size_t e : sets[best])
      if (need[e] > 0) --need[e];
  }
  // Reverse delete: a set taken early whose elements the later ones cover
  // as often as needed adds nothing any more.
  std::vector<int> cov(demand.size(), 0);
  for (std::size_t s : r.chosen)
    for (std::size_t e : sets[s]) ++cov[e];
  for (std::size_t k = r.chosen.size(); k-- > 0;) {
    const auto& elems = sets[r.chosen[k]];
    const bool spare = std::all_of(elems.begin(), elems.end(), [&](std::size_t e) { return cov[e] > demand[e]; });
    if (!spare) continue;
    for (std::size_t e : elems) --cov[e];
    r.chosen.erase(r.chosen.begin() + static_cast<std::ptrdiff_t>(k));
    r.gain.erase(r.gain.begin() + static_cast<std::ptrdiff_t>(k));
    ++r.pruned;
  }
  r.left = need;
  for (int n : need) {
    if (n <= 0) continue;
    r.shortfall += static_cast<std::size_t>(n);
    ++r.unmet_elements;
  }
  return r;
}

}  // namespace ovicut::sim
