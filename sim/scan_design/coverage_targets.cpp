#include "sim/scan_design/coverage_targets.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <tuple>

#include "algo/cloud/merge.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "algo/plan/planner.hpp"
#include "sim/scanner/scan_set.hpp"

namespace ovicut::sim {
namespace {

// Cells of the given edge: the centroid of the points in each.
class CellSum {
 public:
  explicit CellSum(double cell) : cell_(cell) {}
  void add(const Vec3& p) {
    auto key =
        std::make_tuple(static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_)),
                        static_cast<long>(std::floor(p.z() / cell_)));
    auto [it, fresh] = cells_.try_emplace(key, Vec3::Zero(), 0);  // Eigen leaves a default Vec3 uninitialised
    it->second.first += p;
    ++it->second.second;
  }
  template <class F>
  void for_each_centroid(F f) const {
    for (const auto& [key, v] : cells_) f(v.first / static_cast<double>(v.second));
  }

 private:
  double cell_;
  std::map<std::tuple<long, long, long>, std::pair<Vec3, int>> cells_;
};

CoverageTarget on_surface(const CarcassModel& carcass, const Vec3& p, TargetKind kind, int cut, int views) {
  CoverageTarget t;
  t.n = carcass.surface_normal(p);
  t.p = p - carcass.signed_distance(p) * t.n;
  t.n = carcass.surface_normal(t.p);
  t.kind = kind;
  t.cut = cut;
  t.views = views;
  return t;
}

}  // namespace

const char* target_kind_name(TargetKind k) {
  switch (k) {
    case TargetKind::Cut:
      return "cut";
    case TargetKind::Neck:
      return "neck end";
    case TargetKind::Hindleg:
      return "hind-leg ends";
    case TargetKind::ForelegTip:
      return "foreleg tip";
    case TargetKind::Centre:
      return "middle third";
  }
  return "?";
}

Expected<std::vector<CoverageTarget>, std::string> coverage_targets(const config::CellConfig& cfg,
                                                                    const plan::PlanParams& prm,
                                                                    const cloud::CropSet& crop,
                                                                    const CarcassModel& carcass, std::uint64_t seed,
                                                                    const TargetOptions& o) {
  ScanSet set;
  if (auto r = simulate_scans(cfg, carcass, seed, set); !r) return unexpected("reference scans: " + r.error());
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  cloud::MergeCounts counts;
  for (std::size_t i = 0; i < set.clouds.size(); ++i)
    cloud::merge_carcass_scan(cfg.sim.true_Y, set.flange[i], cfg.sim.true_X, crop, set.clouds[i].points(), grid,
                              counts);
  auto planner = std::make_unique<plan::Planner>(prm);
  planner->prepare(grid);
  auto res = planner->plan(counts.in);
  if (!res) return unexpected("reference plan refused: " + std::string(res.error().message.data()));
  const plan::Plan& p = **res;
  const plan::Landmarks& L = p.landmarks;

  std::vector<CoverageTarget> out;
  for (const plan::Cut& c : p.cuts)
    for (const auto& w : c.waypoints) out.push_back(on_surface(carcass, w.p, TargetKind::Cut, c.id, 1));

  CellSum neck(o.cell_mm), hind(o.cell_mm), tip0(o.cell_mm), tip1(o.cell_mm), mid(2 * o.cell_mm);
  const double third = (L.z_max - L.z_min) / 3;
  for (const auto& q : planner->filtered()) {
    const Vec3 v(q.x(), q.y(), q.z());
    const double r = std::hypot(v.x() - L.centre.x(), v.y() - L.centre.y());
    if (v.z() < L.z_neck + 20 && r < prm.centre_radius_mm) neck.add(v);
    if (v.z() > L.z_hindleg - 20) hind.add(v);
    if ((v - L.foreleg_tip[0]).norm() < 30) tip0.add(v);
    if ((v - L.foreleg_tip[1]).norm() < 30) tip1.add(v);
    if (v.z() > L.z_min + third && v.z() < L.z_max - third) mid.add(v);
  }
  const int lv = o.landmark_views;
  neck.for_each_centroid([&](const Vec3& c) { out.push_back(on_surface(carcass, c, TargetKind::Neck, 0, lv)); });
  hind.for_each_centroid(
      [&](const Vec3& c) { out.push_back(on_surface(carcass, c, TargetKind::Hindleg, 0, o.hind_views)); });
  const int tv = o.tip_views;
  tip0.for_each_centroid([&](const Vec3& c) { out.push_back(on_surface(carcass, c, TargetKind::ForelegTip, 0, tv)); });
  tip1.for_each_centroid([&](const Vec3& c) { out.push_back(on_surface(carcass, c, TargetKind::ForelegTip, 0, tv)); });
  mid.for_each_centroid([&](const Vec3& c) { out.push_back(on_surface(carcass, c, TargetKind::Centre, 0, 1)); });
  return out;
}

}  // namespace ovicut::sim
