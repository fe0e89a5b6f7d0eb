#include "sim/carcass/carcass_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/carcass/sim_random.hpp"

namespace ovicut::sim {
namespace {

Mat3 rz(double rad) { return Eigen::AngleAxisd(rad, Vec3::UnitZ()).toRotationMatrix(); }

// Draws a carcass; with `mid` every draw is the middle of its range.
CarcassParams make_params(Rng& rng, bool mid) {
  auto u = [&](double lo, double hi) { return mid ? 0.5 * (lo + hi) : rng.uniform(lo, hi); };
  CarcassParams p;
  p.centre_x_mm = u(1300, 1500);
  p.centre_y_mm = u(-30, 30);
  p.z_neck_mm = u(350, 550);
  p.yaw_deg = u(-10, 10);
  const double H = u(850, 1450);
  const double W = u(120, 235);  // half-width at the rack/loin
  p.height_mm = H;
  const double wn = u(45, 65), bn = wn * u(0.9, 1.1), fn = wn * u(0.75, 0.95);
  const double kd = u(0.85, 1.1);
  auto body = [&](double f, double w) { return BodyKnot{f, w, 0.52 * w * kd, 0.36 * w * kd}; };
  p.body = {BodyKnot{0.0, wn, bn, fn},    BodyKnot{0.11, 1.08 * wn, 1.08 * bn, 1.08 * fn},
            body(0.21, 0.75 * W),         body(0.31, 0.93 * W),
            body(0.45, W * u(1.0, 1.06)), body(0.60, W),
            body(0.69, W * u(0.95, 1.0)), body(0.765, 0.90 * W)};
  double max_half_width = 0;
  for (const auto& k : p.body) max_half_width = std::max(max_half_width, k.half_width_mm);

  // Hind legs: from the rump up to the hook in a V; one end highest (= height).
  const int top_leg = mid ? 1 : static_cast<int>(rng.next() & 1u);
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    LimbParams& L = p.hind_legs[static_cast<std::size_t>(i)];
    L.root = Vec3(0.0, s * 0.45 * W * u(0.9, 1.1), 0.68 * H);
    L.root_radius_mm = 0.38 * W;
    L.end_radius_mm = u(22, 30);
    const double spread = std::max(0.6 * W, 90.0) + u(0, 60);
    L.z_cut_mm = i == top_leg ? H : H - u(0, 15);
    L.end = Vec3(u(-20, 20), s * spread, L.z_cut_mm - 0.5 * L.end_radius_mm);
  }

  // Forelegs: from the shoulders outward (toward the back by psi), alpha below
  // horizontal, reaching past the widest body so each tip is its side's extreme.
  const double z_sh = 0.26 * H * u(0.95, 1.05);
  const double w_sh = 0.85 * W;  // about the body's half-width there
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    LimbParams& L = p.forelegs[static_cast<std::size_t>(i)];
    L.root = Vec3(0.0, s * 0.45 * w_sh, z_sh);
    L.root_radius_mm = u(38, 48);
    L.end_radius_mm = u(20, 26);
    const double psi = deg2rad(u(10, 30));
    double alpha = deg2rad(u(0, 45));
    const Vec3 dir_h(std::sin(psi), s * std::cos(psi), 0.0);
    const double reach = max_half_width + 60 + u(0, 80) - L.end_radius_mm;  // tip centre from the axis
    const Vec3 r(L.root.x(), L.root.y(), 0.0);
    const double ru = r.dot(dir_h);
    const double lam = -ru + std::sqrt(ru * ru - r.squaredNorm() + reach * reach);  // horizontal run
    const double z_min = L.end_radius_mm + 40;                                      // tip above the neck end
    if (z_sh - lam * std::tan(alpha) < z_min) alpha = std::atan((z_sh - z_min) / lam);
    L.end = L.root + lam * dir_h + Vec3(0, 0, -lam * std::tan(alpha));
    p.foreleg_below_horizontal_deg[static_cast<std::size_t>(i)] = rad2deg(alpha);
    p.foreleg_toward_back_deg[static_cast<std::size_t>(i)] = rad2deg(psi);
  }
  return p;
}

}  // namespace

CarcassModel CarcassModel::random(std::uint64_t seed) {
  Rng rng(seed);
  return CarcassModel(make_params(rng, false));
}

CarcassModel CarcassModel::nominal() {
  Rng rng(0);
  return CarcassModel(make_params(rng, true));
}

CarcassModel::CarcassModel(const CarcassParams& p) : params_(p) {
  frame_ = Pose{rz(deg2rad(p.yaw_deg)), Vec3(p.centre_x_mm, p.centre_y_mm, p.z_neck_mm)};
  std::vector<double> z;
  std::vector<shape::Section> s;
  for (const auto& k : p.body) {
    z.push_back(k.z_frac * p.height_mm);
    s.push_back(shape::Section{k.half_width_mm, k.back_mm, k.belly_mm});
  }
  body_ = shape::Loft(z, s);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& h = p.hind_legs[i];
    limbs_[i] = shape::RoundCone(h.root, h.root_radius_mm, h.end, h.end_radius_mm, h.z_cut_mm);
    const auto& f = p.forelegs[i];
    limbs_[2 + i] = shape::RoundCone(f.root, f.root_radius_mm, f.end, f.end_radius_mm, f.z_cut_mm);
  }
  compute_truth();
}

void CarcassModel::compute_truth() {
  const CarcassParams& p = params_;
  CarcassTruth& t = truth_;
  t.z_neck = p.z_neck_mm;  // the flat neck end: its rim is seen from every side
  double top = -1e30;
  for (const auto& h : p.hind_legs) top = std::max(top, h.z_cut_mm);
  t.z_hindleg = p.z_neck_mm + top;  // the cut end of the higher hind leg

  // Centre line: centroid of the body surface in the middle third of the
  // height, over the part the scans see (outward normal within 120 deg of
  // +x of {O2}), weighted by area (what a voxel grid makes of a merged cloud).
  const double H = t.z_hindleg - t.z_neck;
  double sx = 0, sy = 0, sw = 0;
  constexpr int kSteps = 720;
  for (double zc = H / 3; zc <= 2 * H / 3; zc += 4.0) {
    const shape::Section sec = body_.section(zc);
    for (int k = 0; k < kSteps; ++k) {
      const double th = 2 * kPi * (k + 0.5) / kSteps, c = std::cos(th), sn = std::sin(th);
      const double a = c >= 0 ? sec.back_mm : sec.belly_mm;
      const Vec3 n_w = frame_.R * Vec3(c / a, sn / sec.half_width_mm, 0).normalized();
      if (n_w.x() < -0.5) continue;
      const double w = std::hypot(a * sn, sec.half_width_mm * c);
      const Vec3 q = frame_.apply(Vec3(a * c, sec.half_width_mm * sn, zc));
      sx += w * q.x();
      sy += w * q.y();
      sw += w;
    }
  }
  t.centre = Vec3(sx / sw, sy / sw, t.z_neck + 0.5 * H);

  // Foreleg tips: the far end of each foreleg's end sphere, seen from the
  // centre line (on the sphere because each foreleg points outward).
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& f = p.forelegs[i];
    const Vec3 c = frame_.apply(f.end);
    Vec3 h(c.x() - t.centre.x(), c.y() - t.centre.y(), 0.0);
    h.normalize();
    t.foreleg_tip[i] = c + f.end_radius_mm * h;
  }
  if (t.foreleg_tip[0].y() > t.foreleg_tip[1].y()) std::swap(t.foreleg_tip[0], t.foreleg_tip[1]);
  t.z_foreleg = 0.5 * (t.foreleg_tip[0].z() + t.foreleg_tip[1].z());

  // Body width at cut 4 (ratio 0.5): y-extent of the section there.
  const double z4 = t.z_foreleg + 0.5 * (t.z_hindleg - t.z_foreleg) - t.z_neck;
  const shape::Section sec = body_.section(z4);
  double ylo = 1e30, yhi = -1e30;
  for (int k = 0; k < 3600; ++k) {
    const double th = 2 * kPi * k / 3600.0, c = std::cos(th);
    const double a = c >= 0 ? sec.back_mm : sec.belly_mm;
    const Vec3 q = frame_.apply(Vec3(a * c, sec.half_width_mm * std::sin(th), z4));
    ylo = std::min(ylo, q.y());
    yhi = std::max(yhi, q.y());
  }
  t.body_width_cut4 = yhi - ylo;
}

std::array<double, 6> CarcassModel::cut_heights(const config::CuttingConfig& c) const {
  const CarcassTruth& t = truth_;
  std::array<double, 6> z{};
  z[0] = t.z_neck + c.neck_ratio * (t.z_foreleg - t.z_neck);
  for (std::size_t i = 0; i < 5; ++i) z[i + 1] = t.z_foreleg + c.ratios[i] * (t.z_hindleg - t.z_foreleg);
  return z;
}

double CarcassModel::signed_distance(const Vec3& p_O2) const {
  const Vec3 p = frame_.R.transpose() * (p_O2 - frame_.t);
  std::array<double, 5> s{body_.signed_distance(p), 0, 0, 0, 0};
  for (std::size_t i = 0; i < 4; ++i) s[i + 1] = limbs_[i].signed_distance(p);
  double out = std::numeric_limits<double>::infinity(), in = 0;
  for (double v : s) {
    if (v >= 0)
      out = std::min(out, v);
    else
      in = std::max(in, -v);
  }
  return in > 0 ? -in : out;
}

bool CarcassModel::contains(const Vec3& p_O2) const {
  const Vec3 p = frame_.R.transpose() * (p_O2 - frame_.t);
  if (body_.bound(p) < 0) return true;
  for (const auto& l : limbs_)
    if (l.signed_distance(p) < 0) return true;
  return false;
}

double CarcassModel::distance_to_surface(const Vec3& p_O2) const { return std::abs(signed_distance(p_O2)); }

bool CarcassModel::intersect(const Vec3& origin, const Vec3& dir, double& t, Vec3& normal) const {
  const Vec3 o = frame_.R.transpose() * (origin - frame_.t);
  const Vec3 d = frame_.R.transpose() * dir;
  double best = std::numeric_limits<double>::infinity();
  Vec3 n_best = Vec3::Zero();
  double th = 0;
  Vec3 nh;
  if (body_.intersect(o, d, 1e-6, 1e9, th, nh)) {
    best = th;
    n_best = nh;
  }
  for (const auto& l : limbs_) {
    if (l.intersect(o, d, 1e-6, std::min(best, 1e9), th, nh) && th < best) {
      best = th;
      n_best = nh;
    }
  }
  if (!std::isfinite(best)) return false;
  t = best;
  normal = frame_.R * n_best;
  return true;
}

}  // namespace ovicut::sim
