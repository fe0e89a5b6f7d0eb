#pragma once
// One sample's residual of AXB = YCZ, its Jacobian and its covariance
// propagated (first order) from the pose noise. Shared by both solvers, the
// uncertainty report and the degeneracy test. See docs/calibration.md.
//
// With P = A X B and Q = Y C Z (both the pose of {T} in {O1}):
//   r = [ theta ; d ],  theta = log(R_P^T R_Q) (rad, in {T}),
//                       d     = t_Q - t_P      (mm, in {O1}).
// Parameters, 18: right perturbations of R_X, R_Y, R_Z (rad), then additive
// t_X, t_Y, t_Z (mm): R_X <- R_X exp(dx), t_X <- t_X + dtx, etc.
// Noise: each measured pose is true * exp(w) (w ~ N(0, s_r^2 I)) and its
// translation is off by v ~ N(0, s_t^2 I); cov(r) = G diag(...) G^T with G
// the 6 x 18 map from (w_A, v_A, w_B, v_B, w_C, v_C) to r.
#include <Eigen/Core>

#include "algo/calib/types.hpp"

namespace ovicut::calib {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec18 = Eigen::Matrix<double, 18, 1>;
using Mat18 = Eigen::Matrix<double, 18, 18>;
using Jac6x18 = Eigen::Matrix<double, 6, 18>;

// Raw residual r of one sample at an estimate.
Vec6 sample_residual(const Sample& s, const Estimate& e);

// Raw residual and its Jacobian with respect to the 18 parameters.
void sample_residual_jacobian(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J);
// Both, and Q_r (sample_rotation_covariance), in one pass. theta, if given:
// the rotation residual r.head<3>() of sample_residual at the same estimate
// (the solver has it from its cost evaluation), so that its log is not taken
// twice.
void sample_linearise(const Sample& s, const Estimate& e, Vec6& r, Jac6x18& J, Mat6& Qr, const Vec3* theta = nullptr);

// Covariance of r propagated from the noise model, at the estimate:
// s_r^2 Q_r + 3 s_t^2 diag(0, 0, 0, 1, 1, 1) + s_o^2 diag(1, 1, 1, 0, 0, 0),
// linear in the three variances
// (what the variance-component estimation of noise_estimate.hpp uses).
Mat6 sample_covariance(const Sample& s, const Estimate& e, const NoiseModel& n);
// Q_r: the covariance of r for unit rotation noise (1 rad^2) on A, B and C
// and no translation noise.
Mat6 sample_rotation_covariance(const Sample& s, const Estimate& e);

// The estimate moved by a parameter step (order above).
Estimate apply_step(const Estimate& e, const Vec18& d);

// Whitened quantities of one sample: rw = L^-1 r, Jw = L^-1 J with L L^T =
// cov. Returns false if the covariance is not positive definite.
bool whiten(const Mat6& cov, Vec6& r, Jac6x18* J);

}  // namespace ovicut::calib
