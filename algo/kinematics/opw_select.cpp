#include <algorithm>
#include <cmath>

#include "algo/kinematics/opw.hpp"

namespace ovicut::kin {
namespace {

// Rounding slack at a limit: a solution 1e-9 rad past it is taken as on it.
constexpr double kLimitSlackRad = 1e-9;
constexpr double kTwoPi = 2.0 * kPi;

// Each axis moved by whole turns to the equivalent inside its limits nearest
// to the seed's angle.
std::optional<Joints> fit(const Joints& q, const JointLimits& lim, const Joints& seed) {
  Joints out{};
  for (std::size_t i = 0; i < 6; ++i) {
    const double kmin = std::ceil((lim.min[i] - kLimitSlackRad - q[i]) / kTwoPi);
    const double kmax = std::floor((lim.max[i] + kLimitSlackRad - q[i]) / kTwoPi);
    if (!(kmin <= kmax)) return std::nullopt;
    const double kbest = std::clamp(std::round((seed[i] - q[i]) / kTwoPi), kmin, kmax);
    out[i] = std::clamp(q[i] + kbest * kTwoPi, lim.min[i], lim.max[i]);
  }
  return out;
}

double distance2(const Joints& a, const Joints& b) {
  double d = 0;
  for (std::size_t i = 0; i < 6; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return d;
}

}  // namespace

std::optional<Joints> inverse_branch(const OpwParameters& p, const JointLimits& lim, const Pose& flange, int branch,
                                     const Joints& seed) {
  if (branch < 0 || branch >= kBranchCount) return std::nullopt;
  const IkSolutions all = inverse(p, flange);
  const auto b = static_cast<std::size_t>(branch);
  if (!all.valid[b]) return std::nullopt;
  return fit(all.q[b], lim, seed);
}

std::optional<IkPick> inverse_nearest(const OpwParameters& p, const JointLimits& lim, const Pose& flange,
                                      const Joints& seed) {
  const IkSolutions all = inverse(p, flange);
  std::optional<IkPick> best;
  double best_d = 0;
  for (int b = 0; b < kBranchCount; ++b) {
    const auto bi = static_cast<std::size_t>(b);
    if (!all.valid[bi]) continue;
    const std::optional<Joints> q = fit(all.q[bi], lim, seed);
    if (!q) continue;
    const double d = distance2(*q, seed);
    if (!best || d < best_d) {
      best = IkPick{*q, b};
      best_d = d;
    }
  }
  return best;
}

}  // namespace ovicut::kin
