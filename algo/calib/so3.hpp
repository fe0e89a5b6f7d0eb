#pragma once
// Small SO(3) helpers for the calibration solvers (radians, fixed-size,
// allocation-free). Rotation vectors use the right-perturbation convention
// R' = R exp(w) throughout.
#include "algo/base/pose.hpp"

namespace ovicut::calib {

Mat3 skew(const Vec3& w);
Mat3 so3_exp(const Vec3& w);
// Rotation vector of R (angle in [0, pi]); robust near 0 and near pi.
Vec3 so3_log(const Mat3& R);
// Inverse of the right Jacobian: log(exp(t) exp(d)) ~ t + jr_inv(t) d.
Mat3 jr_inv(const Vec3& t);
// Nearest orthogonal matrix U V^T (SVD); its determinant may be -1.
Mat3 nearest_orthogonal(const Mat3& M);
// Nearest rotation (determinant +1) in the Frobenius sense.
Mat3 nearest_rotation(const Mat3& M);
// Angle of R1^T R2, radians.
double rotation_angle_between(const Mat3& R1, const Mat3& R2);

}  // namespace ovicut::calib
