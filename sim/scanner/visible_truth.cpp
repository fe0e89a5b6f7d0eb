#include "sim/scanner/visible_truth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/scanner/scan_set.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace ovicut::sim {
namespace {

constexpr double kSameHitMm = 0.5;  // a pixel's hit this near a point (on its ray) is that point

// One scan as the truth needs it: where the scanner stood and what each
// pixel hit (its distance; 0: nothing).
struct ScanImage {
  Pose T;  // {O2} -> {S}
  std::vector<float> depth;
};

// The surface area one rendered point stands for, and how many scans see
// its spot: the area-weighted sums of the definitions are sums over every
// scan's points of area / multiplicity, which counts each patch of the union
// of what the scans see once (no cells, so no boundary cells counted whole).
class FootprintArea {
 public:
  FootprintArea(const config::CellConfig& c, const CarcassModel& carcass, const ScanSet& set)
      : carcass_(carcass),
        cos_max_(std::cos(c.sim.scanner_max_incidence_deg * kPi / 180.0)),
        range_min_(c.scanner.range_min_mm),
        range_max_(c.scanner.range_max_mm) {
    const ScannerModel model(c.scanner, c.sim);
    cols_ = model.columns();
    rows_ = model.rows();
    step_ = std::max(c.sim.point_spacing_mm, 1e-3) / std::max(c.scanner.working_distance_mm, 1.0);
    for (std::size_t i = 0; i < set.clouds.size(); ++i) {
      ScanImage& s = scans_.emplace_back();
      s.T = scanner_in_O2(c.sim, set.flange[i]);
      s.depth.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0.0f);
      for (const auto& p : set.clouds[i].points())
        if (const auto k = pixel(p.cast<double>())) s.depth[*k] = p.norm();
    }
  }

  // The area of point p_O2 rendered by scan i, divided by the number of
  // scans that see it.
  [[nodiscard]] double weight(const Vec3& p_O2, std::size_t i) const {
    const Pose& T = scans_[i].T;
    const Vec3 d = (p_O2 - T.t).normalized();
    const Vec3 n = carcass_.surface_normal(p_O2);
    int seen = 0;
    for (const ScanImage& s : scans_) seen += sees(s, p_O2, n) ? 1 : 0;
    const Vec3 q = T.R.transpose() * (p_O2 - T.t);
    const double u = q.x() / q.z(), w = q.y() / q.z(), t = q.norm();
    // solid angle of a pixel of the (tan ax, tan ay, 1) grid, uniform in ax, ay
    const double omega = step_ * step_ * (1 + u * u) * (1 + w * w) / std::pow(1 + u * u + w * w, 1.5);
    const double cos_inc = std::max(cos_max_, -d.dot(n));
    return t * t * omega / cos_inc / std::max(seen, 1);  // its own scan saw it
  }

 private:
  // The pixel whose ray passes nearest a point q in {S} (ScannerModel::ray).
  [[nodiscard]] std::optional<std::size_t> pixel(const Vec3& q) const {
    if (q.z() <= 0) return std::nullopt;
    const auto col = static_cast<long>(std::floor(std::atan(q.x() / q.z()) / step_ + 0.5 * cols_));
    const auto row = static_cast<long>(std::floor(std::atan(q.y() / q.z()) / step_ + 0.5 * rows_));
    if (col < 0 || row < 0 || col >= cols_ || row >= rows_) return std::nullopt;
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col);
  }

  // Scan s sees point p (outward normal n) as the scanner model renders:
  // in its field of view and range, facing it within the largest incidence,
  // and the first hit of the ray from the scanner. The scan's own image
  // answers the last part where it can: the pixel nearest p's ray passes
  // within a pixel's width of p, so a hit on p's surface differs in depth by
  // at most that width x tan(incidence), and a hit nearer than that is a
  // surface in front. Where the pixel hit nothing or something behind (at
  // grazing incidence a pixel's footprint is several millimetres long, and
  // its own incidence may pass the limit), the ray is cast.
  [[nodiscard]] bool sees(const ScanImage& s, const Vec3& p, const Vec3& n) const {
    const Vec3 q = s.T.R.transpose() * (p - s.T.t);
    const auto k = pixel(q);
    if (!k) return false;
    const double t = q.norm();
    if (t < range_min_ || t > range_max_) return false;
    const Vec3 d = (p - s.T.t) / t;
    const double c = -d.dot(n);
    if (c < cos_max_) return false;
    const double tol = kSameHitMm + t * step_ * std::sqrt(1 - c * c) / c;
    const auto depth = static_cast<double>(s.depth[*k]);
    if (depth > 0 && std::abs(depth - t) <= tol) return true;
    if (depth > 0 && depth < t - tol) return false;
    double hit = 0;
    Vec3 n_hit;
    return carcass_.intersect(s.T.t, d, hit, n_hit) && std::abs(hit - t) <= kSameHitMm;
  }

  static constexpr double kPi = 3.14159265358979323846;
  const CarcassModel& carcass_;
  std::vector<ScanImage> scans_;
  double cos_max_, range_min_, range_max_, step_ = 0;
  int cols_ = 0, rows_ = 0;
};

}  // namespace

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
  std::vector<std::uint16_t> scan_of;  // which scan rendered each point
  for (std::size_t i = 0; i < set.clouds.size(); ++i) {
    const Pose T = scanner_in_O2(c.sim, set.flange[i]);
    for (const auto& p : set.clouds[i].points()) {
      pts.push_back(T.apply(p.cast<double>()));
      scan_of.push_back(static_cast<std::uint16_t>(i));
    }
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

  const FootprintArea area(c, carcass, set);
  auto weight = [&](std::size_t j) { return area.weight(pts[j], scan_of[j]); };

  const double H = zhi - zlo;
  Vec3 sum = Vec3::Zero();
  double wsum = 0;
  for (std::size_t j = 0; j < pts.size(); ++j)
    if (const Vec3& p = pts[j]; p.z() >= zlo + H / 3 && p.z() <= zlo + 2 * H / 3) {
      const double w = weight(j);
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
  for (std::size_t j = 0; j < pts.size(); ++j) {
    const Vec3& p = pts[j];
    if (p.z() >= zlo + H / 2) continue;
    const auto s = static_cast<std::size_t>(side_of(p));
    if (dist(p) < dmax[s] - kTruthTipBandMm) continue;
    const double w = weight(j);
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
