#include "sim/calib/calib_samples.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "algo/calib/so3.hpp"
#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"
#include "sim/calib/view_geometry.hpp"

namespace ovicut::sim {
namespace {

using calib::so3_exp;

Pose noisy(const Pose& p, double sr, double st, std::mt19937_64& g) {
  std::normal_distribution<double> N(0.0, 1.0);
  const Vec3 w(sr * N(g), sr * N(g), sr * N(g));
  const Vec3 v(st * N(g), st * N(g), st * N(g));
  return Pose{p.R * so3_exp(w), p.t + v};
}

bool reachable(const OpwParameters& p, const JointLimits& l, const Pose& flange) {
  return kin::inverse_nearest(p, l, flange, Joints{}).has_value();
}

}  // namespace

CalibSimOptions::CalibSimOptions()
    : scan_robot(kin::irb1600_10_145_parameters()),
      cut_robot(kin::irb6700_200_260_parameters()),
      scan_limits(kin::irb1600_10_145_limits()),
      cut_limits(kin::irb6700_200_260_limits()) {}

calib::Estimate random_cell(std::uint64_t seed, double perturb_deg, double perturb_mm) {
  std::mt19937_64 g(seed ^ 0xC0FFEEULL);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto rot = [&] { return so3_exp(deg2rad(perturb_deg) * Vec3(U(g), U(g), U(g))); };
  auto off = [&] { return Vec3(perturb_mm * U(g), perturb_mm * U(g), perturb_mm * U(g)); };
  calib::Estimate e;
  e.X = Pose{rot(), Vec3(0, 0, 120) + off()};
  e.Y = Pose{so3_exp(Vec3(0, 0, kPi)) * rot(), Vec3(2700, 0, 0) + off()};
  e.Z = Pose{rot(), Vec3(0, 0, 150) + off()};
  return e;
}

bool generate_calib_samples(const calib::Estimate& truth, const CalibSimOptions& o, CalibSimSet& out) {
  out.truth = truth;
  out.measured.clear();
  out.exact.clear();
  out.outlier.fill(false);
  out.outlier_count = 0;
  if (o.samples > calib::kMaxSamples) return false;
  std::mt19937_64 g(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double pi = kPi;
  std::size_t attempts = 0;
  while (out.exact.size() < o.samples) {
    if (++attempts > 200 * o.samples + 1000) return false;
    // Target in {O2}: near x 1400, facing +x, tilted and rolled.
    const Vec3 pT(1400 + 100 * (U(g) - 0.5), 500 * (U(g) - 0.5), 650 + 800 * U(g));
    const Vec3 nT = in_cone(Vec3::UnitX(), deg2rad(o.target_tilt_deg), g);
    const Pose T_O2{frame_with_z(nT, 2 * pi * U(g)), pT};
    const Pose C = T_O2 * truth.Z.inverse();
    if (!reachable(o.cut_robot, o.cut_limits, C)) continue;
    // Scanner in {O1}: on a cone around the target normal, looking at it.
    const Pose T_O1 = truth.Y * T_O2;
    const Vec3 n1 = T_O1.R.col(2);
    const Vec3 v = in_cone(n1, deg2rad(o.view_cone_deg), g);
    const double d = o.range_min_mm + (o.range_max_mm - o.range_min_mm) * U(g);
    const Pose S{frame_with_z(-v, pi * (U(g) - 0.5)), T_O1.t + d * v};
    const Pose A = S * truth.X.inverse();
    if (!reachable(o.scan_robot, o.scan_limits, A)) continue;
    const Pose B = S.inverse() * T_O1;
    out.exact.push_back(calib::Sample{A, B, C});
  }
  const double sr = deg2rad(o.noise_rot_deg);
  for (const calib::Sample& s : out.exact)
    out.measured.push_back(
        calib::Sample{noisy(s.A, sr, o.noise_mm, g), noisy(s.B, sr, o.noise_mm, g), noisy(s.C, sr, o.noise_mm, g)});
  // Gross outliers: the target misread.
  const auto k = static_cast<std::size_t>(std::lround(o.outlier_fraction * static_cast<double>(o.samples)));
  std::array<std::uint16_t, calib::kMaxSamples> idx{};
  for (std::size_t i = 0; i < o.samples; ++i) idx[i] = static_cast<std::uint16_t>(i);
  std::shuffle(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(o.samples), g);
  for (std::size_t j = 0; j < std::min(k, o.samples); ++j) {
    calib::Sample& s = out.measured[idx[j]];
    const double ang = deg2rad(o.outlier_rot_min_deg + (o.outlier_rot_max_deg - o.outlier_rot_min_deg) * U(g));
    const double mm = o.outlier_mm_min + (o.outlier_mm_max - o.outlier_mm_min) * U(g);
    s.B.R = s.B.R * so3_exp(ang * random_unit(g));
    s.B.t = s.B.t + mm * random_unit(g);
    out.outlier[idx[j]] = true;
    ++out.outlier_count;
  }
  return true;
}

}  // namespace ovicut::sim
