#include "sim/scanner/visible_truth.hpp"

#include <cmath>
#include <unordered_map>
#include <vector>

#include "sim/scanner/scan_set.hpp"

namespace ovicut::sim {
namespace {

struct CellAcc {
  Vec3 s = Vec3::Zero();
  int n = 0;
  double w = 0;  // area per point
};

std::uint64_t cell_key(const Vec3& p, double cell) {
  auto q = [cell](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) + (1 << 20)) & 0x1FFFFF;
  };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

}  // namespace

Expected<VisibleTruth, std::string> visible_truth(const config::CellConfig& cfg, const CarcassModel& carcass,
                                                  double spacing_mm, double cell_mm) {
  config::CellConfig c = cfg;
  c.sim.scanner_noise_mm = 0;
  c.sim.stray_fraction = 0;
  c.sim.hole_fraction = 0;
  c.sim.point_spacing_mm = spacing_mm;
  const double k = 2.0 / spacing_mm;
  c.capacity.max_points_per_scan = static_cast<int>(static_cast<double>(cfg.capacity.max_points_per_scan) * k * k);
  ScanSet set;
  if (auto r = simulate_scans(c, carcass, 1, set); !r) return unexpected(r.error());

  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < set.clouds.size(); ++i) {
    const Pose T = scanner_in_O2(c.sim, set.flange[i]);
    for (const auto& p : set.clouds[i].points()) pts.push_back(T.apply(p.cast<double>()));
  }
  if (pts.empty()) return unexpected(std::string("the scans see nothing of the carcass"));
  VisibleTruth out;
  out.points = pts.size();
  CarcassTruth& t = out.truth;
  double zlo = 1e30, zhi = -1e30;
  for (const auto& p : pts) {
    zlo = std::min(zlo, p.z());
    zhi = std::max(zhi, p.z());
  }
  t.z_hindleg = zhi;

  // Area per point: each cell's area (exact normal) shared by its points.
  std::unordered_map<std::uint64_t, CellAcc> cells;
  cells.reserve(pts.size() / 4);
  for (const auto& p : pts) {
    auto& a = cells[cell_key(p, cell_mm)];
    a.s += p;
    ++a.n;
  }
  for (auto& [key, a] : cells) {
    const Vec3 n = carcass.surface_normal(a.s / a.n);
    const double l1 = std::max(1.0, n.cwiseAbs().sum());
    a.w = cell_mm * cell_mm / l1 / a.n;
  }
  auto weight = [&](const Vec3& p) { return cells.at(cell_key(p, cell_mm)).w; };

  const double H = zhi - zlo;
  Vec3 sum = Vec3::Zero();
  double wsum = 0;
  for (const auto& p : pts)
    if (p.z() >= zlo + H / 3 && p.z() <= zlo + 2 * H / 3) {
      const double w = weight(p);
      sum += w * p;
      wsum += w;
    }
  if (wsum <= 0) return unexpected(std::string("no points in the middle third"));
  t.centre = sum / wsum;
  t.centre.z() = zlo + H / 2;

  const double r2 = cfg.cutting.centre_radius_mm * cfg.cutting.centre_radius_mm;
  t.z_neck = 1e30;
  const Mat3 Rt = carcass.frame().R.transpose();
  auto side_of = [&](const Vec3& p) {
    const Vec3 h(p.x() - t.centre.x(), p.y() - t.centre.y(), 0);
    return (Rt * h).y() < 0 ? 0 : 1;
  };
  auto dist = [&](const Vec3& p) { return std::hypot(p.x() - t.centre.x(), p.y() - t.centre.y()); };
  std::array<double, 2> dmax{-1, -1};
  for (const auto& p : pts) {
    const double d = dist(p);
    if (d * d <= r2) t.z_neck = std::min(t.z_neck, p.z());
    if (p.z() < zlo + H / 2) {
      auto& m = dmax[static_cast<std::size_t>(side_of(p))];
      m = std::max(m, d);
    }
  }
  if (dmax[0] < 0 || dmax[1] < 0) return unexpected(std::string("a foreleg is not seen"));
  std::array<Vec3, 2> ts{Vec3::Zero(), Vec3::Zero()};
  std::array<double, 2> tw{0, 0};
  for (const auto& p : pts) {
    if (p.z() >= zlo + H / 2) continue;
    const auto s = static_cast<std::size_t>(side_of(p));
    if (dist(p) < dmax[s] - kTruthTipBandMm) continue;
    const double w = weight(p);
    ts[s] += w * p;
    tw[s] += w;
  }
  for (std::size_t s = 0; s < 2; ++s) t.foreleg_tip[s] = ts[s] / tw[s];
  if (t.foreleg_tip[0].y() > t.foreleg_tip[1].y()) std::swap(t.foreleg_tip[0], t.foreleg_tip[1]);
  t.z_foreleg = 0.5 * (t.foreleg_tip[0].z() + t.foreleg_tip[1].z());
  const double z4 = t.z_foreleg + 0.5 * (t.z_hindleg - t.z_foreleg);
  double ylo = 1e30, yhi = -1e30;
  for (const auto& p : pts)
    if (std::abs(p.z() - z4) <= cfg.cutting.slab_mm) {
      ylo = std::min(ylo, p.y());
      yhi = std::max(yhi, p.y());
    }
  t.body_width_cut4 = yhi - ylo;

  // The cut planes by the spec's ratios (cutting-scheme.md) on these landmarks.
  out.cut_z[0] = t.z_neck + cfg.cutting.neck_ratio * (t.z_foreleg - t.z_neck);
  for (std::size_t i = 0; i + 1 < kTruthPlaneCount; ++i)
    out.cut_z[i + 1] = t.z_foreleg + cfg.cutting.ratios[i] * (t.z_hindleg - t.z_foreleg);
  for (const auto& p : pts)
    for (std::size_t i = 0; i < kTruthPlaneCount; ++i)
      if (std::abs(p.z() - out.cut_z[i]) <= kTruthSlabMm) out.cut_slabs[i].push_back(p);
  return out;
}

}  // namespace ovicut::sim
