#include "sim/scanner/visible_truth.hpp"

#include <cmath>
#include <unordered_map>
#include <vector>

#include "sim/scanner/scan_set.hpp"

namespace ovicut::sim {

Expected<VisibleTruth, std::string> visible_truth(const config::CellConfig& cfg, const CarcassModel& carcass,
                                                  double spacing_mm) {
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

  struct Acc {
    Vec3 s = Vec3::Zero();
    int n = 0;
  };
  std::unordered_map<std::uint64_t, Acc> vox;
  auto key = [](const Vec3& p) {
    auto q = [](double v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / 2.0)) + (1 << 20)) & 0x1FFFFF;
    };
    return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
  };
  for (const auto& p : pts) {
    auto& a = vox[key(p)];
    a.s += p;
    ++a.n;
  }
  const double H = zhi - zlo;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (const auto& [kk, a] : vox) {
    const Vec3 m = a.s / a.n;
    if (m.z() >= zlo + H / 3 && m.z() <= zlo + 2 * H / 3) {
      sum += m;
      ++n;
    }
  }
  if (n == 0) return unexpected(std::string("no points in the middle third"));
  t.centre = sum / n;
  t.centre.z() = zlo + H / 2;

  const double r2 = cfg.cutting.centre_radius_mm * cfg.cutting.centre_radius_mm;
  t.z_neck = 1e30;
  const Mat3 Rt = carcass.frame().R.transpose();
  double best[2] = {-1, -1};
  for (const auto& p : pts) {
    const Vec3 h(p.x() - t.centre.x(), p.y() - t.centre.y(), 0);
    const double d2 = h.squaredNorm();
    if (d2 <= r2) t.z_neck = std::min(t.z_neck, p.z());
    if (p.z() < zlo + H / 2) {
      const int side = (Rt * h).y() < 0 ? 0 : 1;
      if (d2 > best[side]) {
        best[side] = d2;
        t.foreleg_tip[static_cast<std::size_t>(side)] = p;
      }
    }
  }
  if (best[0] < 0 || best[1] < 0) return unexpected(std::string("a foreleg is not seen"));
  t.z_foreleg = 0.5 * (t.foreleg_tip[0].z() + t.foreleg_tip[1].z());
  const double z4 = t.z_foreleg + 0.5 * (t.z_hindleg - t.z_foreleg);
  double ylo = 1e30, yhi = -1e30;
  for (const auto& p : pts)
    if (std::abs(p.z() - z4) <= cfg.cutting.slab_mm) {
      ylo = std::min(ylo, p.y());
      yhi = std::max(yhi, p.y());
    }
  t.body_width_cut4 = yhi - ylo;
  return out;
}

}  // namespace ovicut::sim
