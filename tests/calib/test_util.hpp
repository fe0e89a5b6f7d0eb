#pragma once
// Helpers shared by the calibration tests.
#include <memory>

#include "algo/calib/so3.hpp"
#include "algo/calib/types.hpp"
#include "sim/calib/calib_samples.hpp"

namespace ovicut::calib::test {

inline double rot_err_deg(const Pose& a, const Pose& b) { return rad2deg(rotation_angle_between(a.R, b.R)); }
inline double trans_err_mm(const Pose& a, const Pose& b) { return (a.t - b.t).norm(); }

struct Errors {
  double rot_deg = 0;  // max over X, Y, Z
  double trans_mm = 0;
};
inline Errors errors(const Estimate& e, const Estimate& t) {
  Errors r;
  const Pose* a[3] = {&e.X, &e.Y, &e.Z};
  const Pose* b[3] = {&t.X, &t.Y, &t.Z};
  for (int k = 0; k < 3; ++k) {
    r.rot_deg = std::max(r.rot_deg, rot_err_deg(*a[k], *b[k]));
    r.trans_mm = std::max(r.trans_mm, trans_err_mm(*a[k], *b[k]));
  }
  return r;
}

// A simulated set on the heap (it is large); cell and poses from `seed`.
inline std::unique_ptr<sim::CalibSimSet> make_set(std::uint64_t seed, std::size_t n, double rot_deg, double mm,
                                                  double outliers = 0.0, double perturb_deg = 10,
                                                  double perturb_mm = 30) {
  auto set = std::make_unique<sim::CalibSimSet>();
  sim::CalibSimOptions o;
  o.samples = n;
  o.noise_rot_deg = rot_deg;
  o.noise_mm = mm;
  o.outlier_fraction = outliers;
  o.seed = seed;
  if (!sim::generate_calib_samples(sim::random_cell(seed, perturb_deg, perturb_mm), o, *set)) return nullptr;
  return set;
}

}  // namespace ovicut::calib::test
