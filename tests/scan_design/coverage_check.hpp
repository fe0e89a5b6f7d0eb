#pragma once
// The coverage check of a scan pose set (docs/cell.md, "Scan pose design"):
// one simulated carcass scanned with the poses under test and with the
// paper's 5 x 5 reference poses, both planned by the real planner; the
// plan from the poses under test must hold the planner issue's quality:
//   - planned (not refused), seven cuts of at least 5 waypoints each;
//   - z_neck, z_foreleg, z_hindleg and the six horizontal cut planes within
//     2 mm of the model's truth; the foreleg tips within 4 mm, the centre
//     line within 20 mm (x) and 8 mm (y) (as tests/plan/plan_sim_test.cpp);
//   - every waypoint within 2 mm of the true surface;
//   - cuts to the edges: each horizontal cut spans the reference plan's
//     cut in y to within 6 mm at both ends, in as many parts.
// Returns what failed (empty: all held) and the largest errors.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "algo/cloud/merge.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "algo/plan/planner.hpp"
#include "app/planning/plan_params_from_config.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_set.hpp"

namespace ovicut::test {

struct CoverageOutcome {
  std::vector<std::string> failures;
  double landmark = 0, plane = 0, surface = 0, edge = 0;  // largest errors, mm
  double reference_landmark = 0, reference_tip = 0;       // the reference plan's, for comparison
};

inline constexpr double kLandmarkTolMm = 2.0, kPlaneTolMm = 2.0, kSurfaceTolMm = 2.0, kEdgeTolMm = 6.0;

// One planner and grid, reused (a planner reserves its capacity up front).
class CoveragePlanner {
 public:
  explicit CoveragePlanner(const config::CellConfig& cfg) : cfg_(cfg) {
    prm_ = app::plan_params_from_config(cfg, cfg.sim.true_Y);
    prm_.check_reach = false;  // geometry: reach is plan_reach_test's
    planner_ = std::make_unique<plan::Planner>(prm_);
    grid_.reserve(prm_.max_voxels, static_cast<float>(prm_.voxel_mm));
    app::crop_set_from_config(cfg, crop_);
  }
  // Scans the carcass with `poses` and plans; nullptr (and why) if refused.
  const plan::Plan* plan(const std::vector<config::ScanPose>& poses, const sim::CarcassModel& carcass,
                         std::uint64_t seed, std::string& why) {
    config::CellConfig c = cfg_;
    c.scan.poses = poses;
    if (auto r = sim::simulate_scans(c, carcass, seed, set_); !r) {
      why = "scans: " + r.error();
      return nullptr;
    }
    grid_.clear();
    cloud::MergeCounts counts;
    for (std::size_t i = 0; i < set_.clouds.size(); ++i)
      cloud::merge_carcass_scan(c.sim.true_Y, set_.flange[i], c.sim.true_X, crop_, set_.clouds[i].points(), grid_,
                                counts);
    planner_->prepare(grid_);
    auto res = planner_->plan(counts.in);
    if (!res) {
      why = res.error().message.data();
      return nullptr;
    }
    return *res;
  }

 private:
  const config::CellConfig& cfg_;
  plan::PlanParams prm_;
  std::unique_ptr<plan::Planner> planner_;
  cloud::VoxelGrid grid_;
  cloud::CropSet crop_;
  sim::ScanSet set_;
};

inline CoverageOutcome check_coverage(const config::CellConfig& cfg, const std::vector<config::ScanPose>& poses,
                                      const std::vector<config::ScanPose>& reference, const sim::CarcassModel& carcass,
                                      std::uint64_t seed) {
  CoverageOutcome out;
  auto fail = [&](const std::string& s) { out.failures.push_back(s); };
  char buf[200];
  CoveragePlanner planner(cfg);
  std::string why;
  const plan::Plan* ref = planner.plan(reference, carcass, seed, why);
  if (!ref) {
    fail("reference plan refused: " + why);
    return out;
  }
  // The reference plan's cut extents (the planner's Plan lives until its next call).
  std::array<double, plan::kCutCount> ref_lo{}, ref_hi{};
  std::array<int, plan::kCutCount> ref_parts{};
  for (std::size_t c = 0; c < plan::kCutCount; ++c) {
    ref_lo[c] = 1e30, ref_hi[c] = -1e30;
    for (const auto& w : ref->cuts[c].waypoints)
      ref_lo[c] = std::min(ref_lo[c], w.p.y()), ref_hi[c] = std::max(ref_hi[c], w.p.y());
    ref_parts[c] = ref->cuts[c].parts;
  }
  const auto& t = carcass.truth();
  out.reference_landmark =
      std::max({std::abs(ref->landmarks.z_neck - t.z_neck), std::abs(ref->landmarks.z_foreleg - t.z_foreleg),
                std::abs(ref->landmarks.z_hindleg - t.z_hindleg)});
  for (std::size_t s = 0; s < 2; ++s)
    out.reference_tip = std::max(out.reference_tip, std::abs(ref->landmarks.foreleg_tip[s].z() - t.foreleg_tip[s].z()));
  const plan::Plan* p = planner.plan(poses, carcass, seed, why);
  if (!p) {
    fail("plan refused: " + why);
    return out;
  }
  const auto& L = p->landmarks;
  const std::array<std::pair<const char*, double>, 3> lm{{{"z_neck", L.z_neck - t.z_neck},
                                                          {"z_foreleg", L.z_foreleg - t.z_foreleg},
                                                          {"z_hindleg", L.z_hindleg - t.z_hindleg}}};
  for (const auto& [name, e] : lm) {
    out.landmark = std::max(out.landmark, std::abs(e));
    if (std::abs(e) > kLandmarkTolMm) std::snprintf(buf, sizeof buf, "%s off by %+.2f mm", name, e), fail(buf);
  }
  for (std::size_t s = 0; s < 2; ++s) {
    const double e = L.foreleg_tip[s].z() - t.foreleg_tip[s].z();
    if (std::abs(e) > 4.0) std::snprintf(buf, sizeof buf, "foreleg tip %zu off by %+.2f mm", s, e), fail(buf);
  }
  if (std::abs(L.centre.x() - t.centre.x()) > 20.0 || std::abs(L.centre.y() - t.centre.y()) > 8.0)
    std::snprintf(buf, sizeof buf, "centre line off by %+.1f, %+.1f mm", L.centre.x() - t.centre.x(),
                  L.centre.y() - t.centre.y()),
        fail(buf);
  const auto zt = carcass.cut_heights(cfg.cutting);
  const std::array<int, 6> ids{1, 3, 4, 5, 6, 7};
  for (std::size_t k = 0; k < 6; ++k) {
    const plan::Cut& c = p->cuts[static_cast<std::size_t>(ids[k] - 1)];
    const double e = c.plane_point.z() - zt[k];
    out.plane = std::max(out.plane, std::abs(e));
    if (std::abs(e) > kPlaneTolMm) std::snprintf(buf, sizeof buf, "cut %d plane off by %+.2f mm", c.id, e), fail(buf);
  }
  for (const plan::Cut& c : p->cuts) {
    const auto ci = static_cast<std::size_t>(c.id - 1);
    if (c.waypoints.size() < 5) {
      std::snprintf(buf, sizeof buf, "cut %d has %zu waypoints", c.id, c.waypoints.size()), fail(buf);
      continue;
    }
    double lo = 1e30, hi = -1e30, dmax = 0;
    for (const auto& w : c.waypoints) {
      lo = std::min(lo, w.p.y()), hi = std::max(hi, w.p.y());
      dmax = std::max(dmax, carcass.distance_to_surface(w.p));
    }
    out.surface = std::max(out.surface, dmax);
    if (dmax > kSurfaceTolMm)
      std::snprintf(buf, sizeof buf, "cut %d: a waypoint %.2f mm off the surface", c.id, dmax), fail(buf);
    if (c.id == 2) continue;  // cut 2 joins cut 5's first waypoint to cut 1's: their ends are checked
    const double short_lo = lo - ref_lo[ci], short_hi = ref_hi[ci] - hi;
    out.edge = std::max({out.edge, short_lo, short_hi});
    if (short_lo > kEdgeTolMm || short_hi > kEdgeTolMm)
      std::snprintf(buf, sizeof buf, "cut %d short of the edges by %.1f (low y), %.1f (high y) mm", c.id, short_lo,
                    short_hi),
          fail(buf);
    if (c.parts != ref_parts[ci])
      std::snprintf(buf, sizeof buf, "cut %d in %d parts, the reference in %d", c.id, c.parts, ref_parts[ci]),
          fail(buf);
  }
  return out;
}

}  // namespace ovicut::test
