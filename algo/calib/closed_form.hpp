#pragma once
// Closed-form solutions of AXB = YCZ, no initial guess needed.
//
// Rotations (the Kronecker formulation solved in stages, never the 90 x 90
// problem): vec(R_A R_X R_B) = (R_B^T (x) R_A) vec(R_X) and vec(R_Y R_C R_Z)
// = (vec(R_C)^T (x) I9) vec(R_Z^T (x) R_Y). The 81 unknowns w of the second
// product are eliminated in closed form (their normal matrix is S (x) I9 with
// S = sum vec(R_C) vec(R_C)^T, 9 x 9), leaving a 9 x 9 symmetric matrix whose
// smallest eigenvector is vec(R_X) up to scale. Then R_Y, R_Z^T from
// M_i R_Z^T = R_Y R_C,i with M_i = R_A R_X R_B: the top singular pair of
// K = sum R_C^T (x) M^T (9 x 9). All normal matrices are accumulated sample
// by sample (O(n) time, fixed memory).
//
// Translations (seed Eqs. 14-16): [R_A, -I, -R_Y R_C] t = R_Y t_C - t_A -
// R_A R_X t_B, least squares over the samples (9 x 9 normal equations).
#include "algo/calib/residual_model.hpp"
#include "algo/calib/types.hpp"

namespace ovicut::calib {

// Samples with use[i] false are skipped (use may be empty: all used).
struct Rotations {
  Mat3 RX, RY, RZ;
};
Rotations closed_form_rotations(SampleSpan s, std::span<const bool> use);

// Translations for given rotations; returns false if the 9 x 9 normal matrix
// is singular. The rotations of e are kept, its translations replaced.
bool solve_translations(SampleSpan s, std::span<const bool> use, Estimate& e);

// Both, the start of `robust` and of `paper --init closed-form`.
Expected<Estimate, CalibError> closed_form(SampleSpan s, std::span<const bool> use);

// The smallest eigenvalues (relative to n, in [0, 3]) of the rotation and
// translation parts of the unweighted normal matrix at an estimate; a zero
// means a direction the samples do not determine (degeneracy test).
struct Identifiability {
  double rot_min_eig = 0;
  double trans_min_eig = 0;
};
Identifiability identifiability(SampleSpan s, std::span<const bool> use, const Estimate& e);

// Threshold on both eigenvalues below which a set is refused as degenerate
// (docs/calibration.md explains the value).
inline constexpr double kDegenerateEig = 2e-4;

}  // namespace ovicut::calib
