#pragma once
// Greedy weighted set multicover: element e must be covered demand[e] times
// (by distinct sets); each step takes the set that covers the most
// still-needed element-views (ties: the lower index), until none adds
// min_gain or more (1: until none adds any, a full cover).
// Then a reverse delete drops any taken set the others make redundant.
// The classic ln(n)-approximation of the fewest sets; a demand no sets can
// meet is met as far as they can (the shortfall is reported).
#include <cstddef>
#include <vector>

namespace ovicut::sim {

struct CoverResult {
  std::vector<std::size_t> chosen;  // set indices, in the order taken
  std::vector<std::size_t> gain;    // element-views each added
  std::vector<int> left;            // per element: views still unmet at the end
  std::size_t shortfall = 0;        // element-views left unmet (none of the sets gives them, or below min_gain)
  std::size_t unmet_elements = 0;   // elements with any view unmet
  std::size_t pruned = 0;           // sets the reverse delete dropped
};

// sets[s]: the elements set s covers (each once).
CoverResult greedy_multicover(const std::vector<std::vector<std::size_t>>& sets, const std::vector<int>& demand,
                              std::size_t min_gain = 1);

}  // namespace ovicut::sim
