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
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "algo/cloud/rigid.hpp"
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
  // cuts 1, 3..7: largest distance from the visible surface on the true plane
  // to the cut's path (its waypoints joined within each part): a path cut
  // short, or bridging visible surface, leaves surface far from it.
  std::array<double, 6> gap{};
};

// Largest distance from any of `surface` to the polyline of `cut` (segments
// only between waypoints of the same part). Surface is a patch: a point with
// fewer than kPatchPoints of the render within kPatchMm (a single grazing
// ray) is not counted.
inline constexpr std::size_t kPatchPoints = 3;
inline constexpr double kPatchMm = 5.0;
inline double coverage_gap(const std::vector<Vec3>& surface, const plan::Cut& cut) {
  double worst = 0;
  const auto& w = cut.waypoints;
  // neighbour counts through a sort by x (the render holds ~10^4 points per plane)
  std::vector<std::size_t> by_x(surface.size());
  for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return surface[a].x() < surface[b].x(); });
  std::vector<std::size_t> around(surface.size(), 0);
  for (std::size_t a = 0; a < by_x.size(); ++a)
    for (std::size_t b = a; b < by_x.size() && surface[by_x[b]].x() - surface[by_x[a]].x() <= kPatchMm; ++b)
      if ((surface[by_x[a]] - surface[by_x[b]]).squaredNorm() <= kPatchMm * kPatchMm) {
        ++around[by_x[a]];
        if (b != a) ++around[by_x[b]];
      }
  for (std::size_t qi = 0; qi < surface.size(); ++qi) {
    const Vec3& q = surface[qi];
    if (around[qi] < kPatchPoints) continue;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < w.size(); ++i) {
      best = std::min(best, (q - w[i].p).norm());
      if (i + 1 == w.size() || w[i + 1].part != w[i].part) continue;
      const Vec3 d = w[i + 1].p - w[i].p;
      const double len2 = d.squaredNorm();
      if (len2 <= 0) continue;
      const double u = std::clamp((q - w[i].p).dot(d) / len2, 0.0, 1.0);
      best = std::min(best, (q - (w[i].p + u * d)).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

inline sim::CarcassModel carcass_of(int family, std::uint64_t seed) {
  return family == 1 ? sim::CarcassModel::random(seed) : sim::CarcassModel::random_family2(seed);
}

// What a plan says ({O2}, mm): the landmarks and the heights of cuts 1, 3..7.
struct PlanFigures {
  double z_neck = 0, z_foreleg = 0, z_hindleg = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::array<double, 6> plane_z{};
};

// Plans the scans of `carcass` merged with the calibration X, Y (geometry
// only, no reach check) and measures the plan against the truth t; fills
// `figures` with what the plan says when given. The caller sets family,
// seed and noise.
inline AccuracySample plan_and_measure(const config::CellConfig& cfg, const sim::CarcassModel& carcass,
                                       const sim::VisibleTruth& vt, const sim::ScanSet& set, const Pose& X,
                                       const Pose& Y, PlanFigures* figures = nullptr) {
  AccuracySample s;
  const sim::CarcassTruth& t = vt.truth;
  plan::PlanParams prm = app::plan_params_from_config(cfg, Y);
  prm.check_reach = false;  // geometry only: reach is plan_reach_test's
  auto planner = std::make_unique<plan::Planner>(prm);
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  const std::size_t in = merge_set(cfg, set, X, Y, grid);
  planner->prepare(grid);
  // the scanner poses, for the tip check (OVICUT_ACCURACY_NO_POSES: without, as older callers)
  const std::vector<Pose> scanners = scanner_poses(set, X, Y);
  if (!std::getenv("OVICUT_ACCURACY_NO_POSES")) planner->set_scanners(scanners);
  auto res = planner->plan(in);
  if (!res) {
    s.refused = true;
    s.reason = res.error().message.data();
    if (std::getenv("OVICUT_ACCURACY_VERBOSE")) std::printf("refused: %s\n", s.reason.c_str());
    return s;
  }
  const plan::Plan& p = **res;
  const auto& L = p.landmarks;
  if (std::getenv("OVICUT_ACCURACY_VERBOSE"))
    for (std::size_t k = 0; k < 2; ++k)
      if (L.tip_band[k].missing_seen_mm2 > 0 || L.tip_band[k].hole_shift_z_mm != 0)
        std::printf("[tip %zu: shift %+.2f, missing seen %.0f mm2, hole shift %+.2f] ", k,
                    L.tip_band[k].centroid_shift_z_mm, L.tip_band[k].missing_seen_mm2, L.tip_band[k].hole_shift_z_mm);
  if (std::getenv("OVICUT_ACCURACY_VERBOSE"))
    std::printf(
        "dz_neck %+.2f dz_foreleg %+.2f (tips %+.2f %+.2f) dz_hindleg %+.2f "
        "centre %+.2f %+.2f\n",
        L.z_neck - t.z_neck, L.z_foreleg - t.z_foreleg, L.foreleg_tip[0].z() - t.foreleg_tip[0].z(),
        L.foreleg_tip[1].z() - t.foreleg_tip[1].z(), L.z_hindleg - t.z_hindleg, L.centre.x() - t.centre.x(),
        L.centre.y() - t.centre.y());
  s.landmark = {std::abs(L.z_neck - t.z_neck), std::abs(L.z_foreleg - t.z_foreleg), std::abs(L.z_hindleg - t.z_hindleg),
                (L.centre - t.centre.head<2>()).norm()};
  const std::array<int, 6> ids{1, 3, 4, 5, 6, 7};
  std::array<double, 6> zp{};
  for (std::size_t k = 0; k < 6; ++k) {
    const plan::Cut& cut = p.cuts[static_cast<std::size_t>(ids[k] - 1)];
    zp[k] = cut.plane_point.z();
    s.plane[k] = std::abs(zp[k] - vt.cut_z[k]);
    s.gap[k] = coverage_gap(vt.cut_slabs[k], cut);
  }
  if (std::getenv("OVICUT_ACCURACY_VERBOSE"))
    std::printf("  coverage gaps (cuts 1, 3-7) %.1f %.1f %.1f %.1f %.1f %.1f mm\n", s.gap[0], s.gap[1], s.gap[2],
                s.gap[3], s.gap[4], s.gap[5]);
  for (std::size_t c = 0; c < p.cuts.size(); ++c)
    for (const auto& w : p.cuts[c].waypoints) s.surf[c] = std::max(s.surf[c], carcass.distance_to_surface(w.p));
  if (figures) *figures = PlanFigures{L.z_neck, L.z_foreleg, L.z_hindleg, L.centre, zp};
  return s;
}

// The truth's render spacing. At 1.25 mm the truth's 3 mm area cells go
// empty where the scans see a flank at grazing angles (the render's points
// lie farther apart than a cell there), so that surface loses area and the
// truth's centre line moves by up to 2 mm; from 0.6 mm on it moves by 0.4 mm
// at most (docs/planning.md, "Accuracy against the spec's truth").
inline constexpr double kTruthSpacingMm = 0.6;

inline AccuracySample measure(int family, std::uint64_t seed, double noise_mm) {
  AccuracySample s;
  config::CellConfig cfg = sim_config();
  cfg.sim.scanner_noise_mm = noise_mm;
  const sim::CarcassModel carcass = carcass_of(family, seed);
  auto truth = sim::visible_truth(cfg, carcass, kTruthSpacingMm);
  sim::ScanSet set;
  if (!truth) {
    s.refused = true;
    s.reason = "truth: " + truth.error();
  } else if (auto r = sim::simulate_scans(cfg, carcass, seed, set); !r) {
    s.refused = true;
    s.reason = "scans: " + r.error();
  } else {
    if (std::getenv("OVICUT_ACCURACY_VERBOSE"))
      std::printf("family %d seed %llu noise %.1f: ", family, static_cast<unsigned long long>(seed), noise_mm);
    s = plan_and_measure(cfg, carcass, *truth, set, cfg.sim.true_X, cfg.sim.true_Y);
  }
  s.family = family;
  s.noise_mm = noise_mm;
  s.seed = seed;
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
