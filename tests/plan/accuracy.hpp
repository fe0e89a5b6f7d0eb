#pragma once
// The accuracy harness: one simulated carcass of a shape family
// at a scanner noise, planned from its scans, measured against the truth by
// the spec's definitions on its visible, noise-free surface
// (sim/scanner/visible_truth.hpp, which shares no code with the planner).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "plan_fixture.hpp"
#include "sim/scanner/visible_truth.hpp"

namespace ovicut::test {

struct AccuracySample {
  int family = 1;
  double noise_mm = 0;
  std::uint64_t seed = 0;
  bool refused = false;
  std::string reason;
  // |plan - truth|, mm: z_neck, z_foreleg, z_hindleg, centre (horizontal)
  std::array<double, 4> landmark{};
  std::array<double, 6> plane{};               // cuts 1, 3..7: |z - true z|
  std::array<double, plan::kCutCount> surf{};  // per cut 1..7: largest waypoint distance to the true surface
};

inline sim::CarcassModel carcass_of(int family, std::uint64_t seed) {
  return family == 1 ? sim::CarcassModel::random(seed) : sim::CarcassModel::random_family2(seed);
}

inline AccuracySample measure(int family, std::uint64_t seed, double noise_mm) {
  AccuracySample s;
  s.family = family;
  s.noise_mm = noise_mm;
  s.seed = seed;
  config::CellConfig cfg = sim_config();
  cfg.sim.scanner_noise_mm = noise_mm;
  plan::PlanParams prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  prm.check_reach = false;  // geometry only: reach is plan_reach_test's
  const sim::CarcassModel carcass = carcass_of(family, seed);
  auto truth = sim::visible_truth(cfg, carcass);
  if (!truth) {
    s.refused = true;
    s.reason = "truth: " + truth.error();
    return s;
  }
  const sim::CarcassTruth& t = truth->truth;
  auto planner = std::make_unique<plan::Planner>(prm);
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  sim::ScanSet set;
  if (auto r = sim::simulate_scans(cfg, carcass, seed, set); !r) {
    s.refused = true;
    s.reason = "scans: " + r.error();
    return s;
  }
  const std::size_t in = merge_set(cfg, set, grid);
  planner->prepare(grid);
  auto res = planner->plan(in);
  if (!res) {
    s.refused = true;
    s.reason = res.error().message.data();
    return s;
  }
  const plan::Plan& p = **res;
  const auto& L = p.landmarks;
  if (std::getenv("OVICUT_ACCURACY_VERBOSE"))
    std::printf(
        "family %d seed %llu noise %.1f: dz_neck %+.2f dz_foreleg %+.2f (tips %+.2f %+.2f) dz_hindleg %+.2f "
        "centre %+.2f %+.2f\n",
        family, static_cast<unsigned long long>(seed), noise_mm, L.z_neck - t.z_neck, L.z_foreleg - t.z_foreleg,
        L.foreleg_tip[0].z() - t.foreleg_tip[0].z(), L.foreleg_tip[1].z() - t.foreleg_tip[1].z(),
        L.z_hindleg - t.z_hindleg, L.centre.x() - t.centre.x(), L.centre.y() - t.centre.y());
  s.landmark = {std::abs(L.z_neck - t.z_neck), std::abs(L.z_foreleg - t.z_foreleg), std::abs(L.z_hindleg - t.z_hindleg),
                (L.centre - t.centre.head<2>()).norm()};
  std::array<double, 6> zt{};
  zt[0] = t.z_neck + cfg.cutting.neck_ratio * (t.z_foreleg - t.z_neck);
  for (std::size_t i = 0; i < 5; ++i) zt[i + 1] = t.z_foreleg + cfg.cutting.ratios[i] * (t.z_hindleg - t.z_foreleg);
  const std::array<int, 6> ids{1, 3, 4, 5, 6, 7};
  for (std::size_t k = 0; k < 6; ++k)
    s.plane[k] = std::abs(p.cuts[static_cast<std::size_t>(ids[k] - 1)].plane_point.z() - zt[k]);
  for (std::size_t c = 0; c < p.cuts.size(); ++c)
    for (const auto& w : p.cuts[c].waypoints) s.surf[c] = std::max(s.surf[c], carcass.distance_to_surface(w.p));
  return s;
}

struct Quantiles {
  double median = 0, p95 = 0, max = 0;
};

inline Quantiles quantiles(std::vector<double> v) {
  Quantiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  auto at = [&](double f) { return v[static_cast<std::size_t>(std::lround(f * static_cast<double>(v.size() - 1)))]; };
  q.median = at(0.5);
  q.p95 = at(0.95);
  q.max = v.back();
  return q;
}

}  // namespace ovicut::test
