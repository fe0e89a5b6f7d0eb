#pragma once
// Plain joint least squares on AXB = YCZ, the reference docs/calibration.md compares
// `robust` against on real data. Written independently of the solver (own
// SO(3) maps via Eigen::AngleAxis, numeric Jacobians, dynamic matrices): 18
// parameters, per sample the residual [log(R_P^T R_Q) / s_r ; (t_Q - t_P) /
// s_t] with P = A X B, Q = Y C Z, fixed weights from the prior (only their
// ratio matters), Levenberg-Marquardt from the given start. Allocates; tests
// and benchmarks only.
#include <vector>

#include "algo/calib/types.hpp"

namespace ovicut::calib::test {

Estimate plain_joint_lsq(const std::vector<Sample>& s, const Estimate& start, double s_r_rad, double s_t_mm);

// Held-out prediction errors of an estimate: the rotation angle (deg) and the
// translation (mm) of (AXB)^-1 YCZ, mean and rms over the samples.
struct Prediction {
  double mean_deg = 0, mean_mm = 0, rms_deg = 0, rms_mm = 0;
  std::size_t n = 0;
};
void add_prediction(const std::vector<Sample>& s, const Estimate& e, Prediction& acc);
Prediction finish_prediction(Prediction acc);

}  // namespace ovicut::calib::test
