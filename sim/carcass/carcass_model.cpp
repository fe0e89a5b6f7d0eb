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

// Family 2: a different construction of every part (CarcassParams::family).
CarcassParams make_params_family2(Rng& rng) {
  auto u = [&](double lo, double hi) { return rng.uniform(lo, hi); };
  CarcassParams p;
  p.family = 2;
  p.centre_x_mm = u(1300, 1500);
  p.centre_y_mm = u(-30, 30);
  p.z_neck_mm = u(350, 550);
  p.yaw_deg = u(-6, 6);
  const double H = u(850, 1450);
  const double W = u(115, 225);  // largest half-width
  p.height_mm = H;
  p.body_exponent = u(2.2, 3.4);
  const double arch = u(0, 25);                           // spine toward the back at mid trunk
  const double deep = u(0.45, 0.6), flat = u(0.28, 0.4);  // back and belly depth per half-width
  const double wn = u(40, 60);
  auto knot = [&](double f, double w, double xs) { return BodyKnot{f, w, deep * w, flat * w, xs}; };
  // A rounded neck (the section shrinks over its last 50 mm), the widest
  // section low (the ribs) or high (the loin), a domed rump.
  const double z_wide = u(0.38, 0.58);
  const double top = u(0.70, 0.78);
  const double r50 = 50.0 / H;
  p.body = {knot(0.0, 0.25 * wn, 0),
            knot(0.35 * r50, 0.7 * wn, 0),
            knot(r50, wn, 0),
            knot(0.2, 0.7 * W, 0.3 * arch),
            knot(z_wide, W, arch),
            knot(0.5 * (z_wide + top), u(0.85, 0.97) * W, 0.6 * arch),
            knot(top - 0.03, 0.75 * W, 0.2 * arch),
            knot(top, 0.45 * W, 0)};
  double max_half_width = 0;
  for (const auto& k : p.body) max_half_width = std::max(max_half_width, k.half_width_mm);

  // Hind legs: a thigh from inside the rump to the knee, a shank from the
  // knee up to the hook, cut flat at the top; one end highest (= height).
  const int top_leg = static_cast<int>(rng.next() & 1u);
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    LimbParams thigh;
    thigh.root = Vec3(u(-10, 10), s * 0.4 * W, (top - 0.08) * H);
    thigh.root_radius_mm = 0.36 * W;
    const Vec3 knee(u(-15, 25), s * (0.5 * W + u(20, 60)), (top + 0.08) * H);
    thigh.end = knee;
    thigh.end_radius_mm = u(30, 40);
    p.upper_limbs.push_back(thigh);
    LimbParams& L = p.hind_legs[static_cast<std::size_t>(i)];
    L.root = knee;
    L.root_radius_mm = thigh.end_radius_mm;
    L.end_radius_mm = u(20, 28);
    L.z_cut_mm = i == top_leg ? H : H - u(0, 15);
    L.end = Vec3(u(-20, 20), s * (0.5 * W + u(30, 90)), L.z_cut_mm - 0.3 * L.end_radius_mm);
  }

  // Forelegs: an upper arm from the shoulder to the elbow, a forearm from the
  // elbow out to the tip; the whole limb 230..330 mm, the forearm sloping
  // 5..40 deg below horizontal, its end a sphere of 20..25 mm.
  const double z_sh = u(0.24, 0.3) * H;
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    const double len = u(230, 330), slope = deg2rad(u(5, 40)), psi = deg2rad(u(5, 30));
    const double r_tip = u(20, 25);
    LimbParams arm;
    arm.root = Vec3(u(-10, 15), s * 0.35 * W, z_sh);
    arm.root_radius_mm = u(40, 50);
    const Vec3 dir_h(std::sin(psi), s * std::cos(psi), 0.0);
    const double upper = 0.45 * len;
    arm.end = arm.root + upper * dir_h + Vec3(0, 0, -upper * std::sin(deg2rad(u(0, 20))));
    arm.end_radius_mm = u(28, 34);
    p.upper_limbs.push_back(arm);
    LimbParams& L = p.forelegs[static_cast<std::size_t>(i)];
    L.root = arm.end;
    L.root_radius_mm = arm.end_radius_mm;
    L.end_radius_mm = r_tip;
    const double fore = len - upper;
    L.end = arm.end + fore * (std::cos(slope) * dir_h + Vec3(0, 0, -std::sin(slope)));
    // far enough out that the tip is its side's extreme, above the neck end
    const double reach = std::hypot(L.end.x(), L.end.y()) + r_tip;
    if (reach < max_half_width + 40) L.end += (max_half_width + 40 - reach) * dir_h;
    L.end.z() = std::max(L.end.z(), r_tip + 40);
    p.foreleg_below_horizontal_deg[static_cast<std::size_t>(i)] = rad2deg(slope);
    p.foreleg_toward_back_deg[static_cast<std::size_t>(i)] = rad2deg(psi);
  }
  return p;
}

}  // namespace

CarcassModel CarcassModel::random_family2(std::uint64_t seed) {
  Rng rng(seed ^ 0xF2F2F2F2ull);
  return CarcassModel(make_params_family2(rng));
}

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
    s.push_back(shape::Section{k.half_width_mm, k.back_mm, k.belly_mm, k.spine_x_mm});
  }
  body_ = shape::Loft(z, s, p.body_exponent);
  auto cone = [](const LimbParams& l) {
    return shape::RoundCone(l.root, l.root_radius_mm, l.end, l.end_radius_mm, l.z_cut_mm);
  };
  limbs_ = {cone(p.hind_legs[0]), cone(p.hind_legs[1]), cone(p.forelegs[0]), cone(p.forelegs[1])};
  for (const auto& l : p.upper_limbs) limbs_.push_back(cone(l));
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
    const double ex = 2.0 / p.body_exponent;
    auto pw = [ex](double v) { return (v < 0 ? -1.0 : 1.0) * std::pow(std::abs(v), ex); };
    for (int k = 0; k < kSteps; ++k) {
      const double th = 2 * kPi * (k + 0.5) / kSteps, dth = 2 * kPi / kSteps;
      const double c = std::cos(th), a = c >= 0 ? sec.back_mm : sec.belly_mm;
      const Vec3 q0(sec.spine_x_mm + a * pw(c), sec.half_width_mm * pw(std::sin(th)), zc);
      const Vec3 q1(sec.spine_x_mm + a * pw(std::cos(th + 1e-4)), sec.half_width_mm * pw(std::sin(th + 1e-4)), zc);
      const Vec3 tan = (q1 - q0) / 1e-4;
      const Vec3 n_w = frame_.R * Vec3(tan.y(), -tan.x(), 0).normalized();
      if (n_w.x() < -0.5) continue;
      const double w = tan.norm() * dth;
      const Vec3 q = frame_.apply(q0);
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
    const double th = 2 * kPi * k / 3600.0, c = std::cos(th), sn = std::sin(th);
    const double a = c >= 0 ? sec.back_mm : sec.belly_mm, ex = 2.0 / p.body_exponent;
    const Vec3 q = frame_.apply(Vec3(sec.spine_x_mm + a * (c < 0 ? -1 : 1) * std::pow(std::abs(c), ex),
                                     sec.half_width_mm * (sn < 0 ? -1 : 1) * std::pow(std::abs(sn), ex), z4));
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
  double out = std::numeric_limits<double>::infinity(), in = 0;
  auto add = [&](double v) {
    if (v >= 0)
      out = std::min(out, v);
    else
      in = std::max(in, -v);
  };
  add(body_.signed_distance(p));
  for (const auto& l : limbs_) add(l.signed_distance(p));
  return in > 0 ? -in : out;
}

Vec3 CarcassModel::surface_normal(const Vec3& p_O2) const {
  // A limb whose surface is within kOnLimbMm is the one (the body's exact
  // distance is a slow search; its normal is analytic).
  constexpr double kOnLimbMm = 0.3;
  const Vec3 p = frame_.R.transpose() * (p_O2 - frame_.t);
  double best = kOnLimbMm;
  Vec3 n = body_.normal(p);
  for (const auto& l : limbs_) {
    const double d = std::abs(l.signed_distance(p));
    if (d < best) {
      best = d;
      n = l.normal(p);
    }
  }
  return frame_.R * n;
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
