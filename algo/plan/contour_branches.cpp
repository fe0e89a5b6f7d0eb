// Step 3b of the contour tracer (contour.hpp): the chain between the two
// ends of a part's diameter passes by surface that hangs off it, a groove's
// visible wall say; each such branch is inserted as an excursion.
#include <algorithm>
#include <limits>

#include "algo/plan/contour.hpp"

namespace ovicut::plan {
namespace {
constexpr int kMaxBranches = 8;           // per part
constexpr double kCoverCells = 1.5;       // a node this near the chain is on it
constexpr double kMinBranchCells = 3.0;   // a branch whose tip is nearer the chain is roughness, not a wall
constexpr double kBranchLinkCells = 3.0;  // links within a branch: the chain's split length
}  // namespace

void ContourTracer::follow_branches(double node_mm) {
  const double cover2 = kCoverCells * kCoverCells * node_mm * node_mm;
  const double link2 = kBranchLinkCells * kBranchLinkCells * node_mm * node_mm;
  // Only surface that meets the plane is followed: a near-horizontal
  // surface within the slab but above or below z0 (a crotch's saddle just
  // under the plane) is not on the cut.
  for (std::uint32_t m : members_) handled_[m] = nodes_[m].on_plane ? 0 : 1;
  auto near_chain = [&](std::uint32_t m, std::size_t* at) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < chain_.size(); ++j) {
      const double d2 = (nodes_[m].xy - nodes_[chain_[j]].xy).squaredNorm();
      if (d2 < best) best = d2, *at = j;
    }
    return best;
  };
  for (int it = 0; it < kMaxBranches; ++it) {
    // the uncovered node nearest to the chain is the next branch's root
    std::uint32_t root = std::numeric_limits<std::uint32_t>::max();
    std::size_t attach = 0;
    double root_d2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t m : members_) {
      if (handled_[m]) continue;
      std::size_t j = 0;
      const double d2 = near_chain(m, &j);
      if (d2 <= cover2) {
        handled_[m] = 1;
        continue;
      }
      if (d2 < root_d2) root_d2 = d2, root = m, attach = j;
    }
    if (root == std::numeric_limits<std::uint32_t>::max()) return;
    // the branch: uncovered nodes linked to the root by short links
    branch_.clear();
    branch_.push_back(root);
    handled_[root] = 1;
    for (std::size_t k = 0; k < branch_.size(); ++k)
      for (std::uint32_t m : members_)
        if (!handled_[m] && (nodes_[m].xy - nodes_[branch_[k]].xy).squaredNorm() <= link2) {
          std::size_t j = 0;
          if (near_chain(m, &j) <= cover2) continue;
          handled_[m] = 1;
          branch_.push_back(m);
        }
    // Its tip: the node farthest from the chain. A branch that never gets
    // farther than a few cells is a second row of nodes along the chain (a
    // slanted wall spreads the slab in x and y) or the contour's own
    // roughness, not surface the chain passes by.
    std::uint32_t tip = root;
    double tip_d2 = root_d2;
    for (std::uint32_t m : branch_) {
      std::size_t j = 0;
      if (const double d2 = near_chain(m, &j); d2 > tip_d2) tip_d2 = d2, tip = m;
    }
    if (tip_d2 < kMinBranchCells * kMinBranchCells * node_mm * node_mm) continue;
    dijkstra(root, branch_, link2);
    if (prev_[tip] == std::numeric_limits<std::uint32_t>::max() && tip != root) continue;
    if (chain_.size() + branch_.size() > chain_.capacity()) return;
    // chain[0..attach], root..tip, chain[attach+1..]
    merged_.clear();
    merged_.insert(merged_.end(), chain_.begin(), chain_.begin() + static_cast<std::ptrdiff_t>(attach) + 1);
    const std::size_t from = merged_.size();
    for (std::uint32_t u = tip; u != std::numeric_limits<std::uint32_t>::max(); u = prev_[u]) merged_.push_back(u);
    std::reverse(merged_.begin() + static_cast<std::ptrdiff_t>(from), merged_.end());
    merged_.insert(merged_.end(), chain_.begin() + static_cast<std::ptrdiff_t>(attach) + 1, chain_.end());
    chain_.swap(merged_);
  }
}

}  // namespace ovicut::plan
