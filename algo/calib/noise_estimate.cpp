#include "algo/calib/noise_estimate.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "algo/calib/normal_inverse.hpp"
#include "algo/calib/residual_model.hpp"
#include "algo/calib/whitening.hpp"

namespace ovicut::calib {
namespace {

constexpr double kChi2Dof6Median = 5.3481;
constexpr double kDropShare = 0.05;
constexpr double kOrientStart = 0.1;

// Inverse Cholesky factors W = L^-1 (L L^T = cov) of every sample's
// covariance at the iteration's start estimate and noise: frozen for the
// iteration's step, so the step's cost comparison is between two points of
// one fixed weighted problem. W, not L: whitening is then a product (r_w =
// W r, J_w = W J), and W's columns are the Y = L^-1 S of the variance
// components. 147 kB of solver stack, no heap.
using Factors = std::array<Mat6, kMaxSamples>;

// Huber loss on the whitened residual's norm sqrt(chi^2), written in chi^2:
// quadratic up to the corner k2, linear in sqrt(chi^2) beyond.
double huber(double chi2, double k2) { return chi2 <= k2 ? chi2 : 2.0 * std::sqrt(k2 * chi2) - k2; }
double huber_weight(double chi2, double k2) { return chi2 <= k2 ? 1.0 : std::sqrt(k2 / chi2); }

double median_of(const Chi2& v, std::size_t n) {
  Chi2 tmp = v;
  auto mid = tmp.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(tmp.begin(), mid, tmp.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

// The rotation residuals of the inliers at the last estimate whose cost was
// evaluated: when that estimate is taken, the next linearisation starts from
// them instead of taking the log again. 12 kB of solver stack.
using Rotations = std::array<Vec3, kMaxSamples>;

double cost_at(SampleSpan s, const Mask& use, const Estimate& e, const Factors& L, double k2, Rotations& theta) {
  double cost = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    const Vec6 r_raw = sample_residual(s[i], e);
    theta[i] = r_raw.head<3>();
    const Vec6 r = L[i] * r_raw;
    cost += huber(r.squaredNorm(), k2);
  }
  return cost;
}

}  // namespace

JointReport refine_joint(SampleSpan s, const JointOptions& o, Estimate& e, Mask& use) {
  const std::size_t n = s.size();
  JointReport rep;
  double vr = o.prior.rot_rad * o.prior.rot_rad;
  double vt = o.prior.trans_mm * o.prior.trans_mm;
  // The orientation component starts as large as the rotation noise's share
  // of the rotation residual would be (3 s_r^2): the data move it.
  double vo = o.prior.orient_rad > 0 ? o.prior.orient_rad * o.prior.orient_rad
                                     : (o.estimate_noise ? kOrientStart * 3.0 * vr : 0.0);
  // Floors far below any real noise (10^-4 of the prior): noise-free data
  // must not make a covariance singular.
  const double vr_floor = vr * 1e-8, vt_floor = vt * 1e-8;
  Factors L;
  Rotations theta;
  bool theta_known = false;  // theta holds the inliers' rotation residuals at e
  Chi2 chi2{};
  Mask prev{};
  bool dropped_r = false, dropped_t = false, dropped_o = false;
  double lambda = 1e-4;
  for (int it = 0; it < o.max_iterations; ++it) {
    rep.iterations = it + 1;
    // Normal equations (Huber-weighted for the step, unweighted N for the
    // variance components) and the variance-component sums, accumulated
    // sample by sample.
    Mat18 N = Mat18::Zero(), D = Mat18::Zero(), Mt = Mat18::Zero(), Mo = Mat18::Zero();
    Vec18 g = Vec18::Zero();
    double cost = 0, q_all = 0, q_t = 0, tr_t = 0, q_o = 0, tr_o = 0;
    // One sample's share: W its inverse Cholesky factor, r_w = W r its whitened
    // residual (chi^2 = |r_w|^2), J_raw its Jacobian.
    const auto accumulate = [&](const Mat6& W, const Vec6& r_w, const Jac6x18& J_raw) {
      const Mat18x6 Jt = whitened_jacobian_t(W, J_raw);  // (W J)^T; rows 9-17 of columns 0-2 zero
      const auto Jt_rot = Jt.leftCols<3>(), Jt_tr = Jt.rightCols<3>();
      const double c = r_w.squaredNorm();
      const double w = huber_weight(c, o.huber_chi2);
      cost += huber(c, o.huber_chi2);
      // Lower triangles by rank-3 updates, the rotation rows' part on the
      // leading 9 x 9 block only (at 18 x 6 Eigen's blocked GEMM spends more
      // time packing than multiplying).
      add_lower_rank3<9>(N, Jt_rot, 1.0);
      add_lower_rank3<18>(N, Jt_tr, 1.0);
      if (w < 1.0) {
        add_lower_rank3<9>(D, Jt_rot, 1.0 - w);
        add_lower_rank3<18>(D, Jt_tr, 1.0 - w);
      }
      g.noalias() += w * Jt.lazyProduct(r_w);
      q_all += c;
      // A component C_k = v_k S S^T (S selecting the translation or the
      // orientation rows): with Y = W S, r^T P C_k P r = v_k |Y^T r_w|^2,
      // tr(P C_k) = v_k ||Y||^2, J^T P C_k P J = v_k U U^T, U = J_w^T Y.
      // W is lower triangular: Y_t = W S_t is zero in its rotation rows.
      const auto Wtt = W.bottomRightCorner<3, 3>();
      q_t += 3.0 * vt * (Wtt.transpose() * r_w.tail<3>()).squaredNorm();
      tr_t += 3.0 * vt * Wtt.squaredNorm();
      Mat18x3 Ut, Uo;
      component_images(Jt, W, Ut, Uo);
      add_lower_rank3<18>(Mt, Ut, 3.0 * vt);
      if (vo > 0) {
        const auto Yo = W.leftCols<3>();
        q_o += vo * (Yo.transpose() * r_w).squaredNorm();
        tr_o += vo * Yo.squaredNorm();
        add_lower_rank3<18>(Mo, Uo, vo);
      }
    };

    // 1. Factors and chi^2 of every sample (rejected ones too: they may
    // return) and, after the first iteration, the inlier decision and the
    // sums in the same pass. No rejection during the warm-up: with a prior
    // whose ratio is wrong, a threshold before the noise estimate has moved
    // would cut the set at the wrong place, and the variances estimated on
    // that truncated set would confirm the cut. Gross outliers are held down
    // by the Huber loss.
    const bool reject = o.reject_outliers && it >= o.warmup_iterations;
    const bool decide = it < o.mask_iterations || it == 0;
    std::size_t m = 0;
    Vec6 r_raw;
    Jac6x18 J_raw;
    Mat6 Qr;
    for (std::size_t i = 0; i < n; ++i) {
      sample_linearise(s[i], e, r_raw, J_raw, Qr, theta_known && use[i] ? &theta[i] : nullptr);
      Mat6 cov = Qr * vr;
      cov.diagonal().tail<3>().array() += 3.0 * vt;
      cov.diagonal().head<3>().array() += vo;
      if (!inverse_cholesky(cov, L[i])) {
        rep.ok = false;
        return rep;
      }
      const Vec6 r_w = L[i] * r_raw;
      chi2[i] = r_w.squaredNorm();
      if (it == 0) continue;  // the median scale first (below)
      if (decide) use[i] = !reject || chi2[i] <= o.outlier_chi2;
      if (!use[i]) continue;
      ++m;
      accumulate(L[i], r_w, J_raw);
    }
    // 2. First iteration: the prior scaled so that the median sample has the
    // median chi^2(6), whatever the prior's overall level (without noise
    // estimation, never below the prior: the old floor); then the sums.
    if (it == 0) {
      double s2 = median_of(chi2, n) / kChi2Dof6Median;
      if (!o.estimate_noise) s2 = std::max(1.0, s2);
      if (!(s2 > 1e-16)) s2 = 1e-16;
      vr = std::max(vr * s2, vr_floor);
      vt = std::max(vt * s2, vt_floor);
      vo *= s2;
      const double f = std::sqrt(s2);
      for (std::size_t i = 0; i < n; ++i) {
        L[i] /= f;
        chi2[i] /= s2;
        use[i] = true;
        ++m;
        sample_residual_jacobian(s[i], e, r_raw, J_raw);
        accumulate(L[i], L[i] * r_raw, J_raw);
      }
    }
    rep.inliers = m;
    rep.noise = {std::sqrt(vr), std::sqrt(vt), std::sqrt(vo)};
    if (m < kMinInliers) return rep;
    N.triangularView<Eigen::StrictlyUpper>() = N.transpose();
    D.triangularView<Eigen::StrictlyUpper>() = D.transpose();
    Mt.triangularView<Eigen::StrictlyUpper>() = Mt.transpose();
    Mo.triangularView<Eigen::StrictlyUpper>() = Mo.transpose();

    const Mat18 H = N - D;

    // 5. One Levenberg-Marquardt step on X, Y, Z with these weights.
    theta_known = false;
    bool settled = false;
    for (int tries = 0; tries < 12; ++tries) {
      Mat18 A = H;
      A.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
      Eigen::LDLT<Mat18> ldlt(A);
      const Vec18 d = -ldlt.solve(g);
      if (ldlt.info() != Eigen::Success || !d.allFinite()) {
        lambda *= 10;
        continue;
      }
      // Settled when the step moves the parameters by less than 1e-3 of
      // their standard deviations (d^T H d is the step's squared length in
      // those units): further steps change nothing that matters, while an
      // absolute tolerance near rounding never fires once the weights move.
      const bool tiny = d.dot(H * d) < 1e-4 ||
                        (d.head<9>().cwiseAbs().maxCoeff() < 1e-10 && d.tail<9>().cwiseAbs().maxCoeff() < 1e-7);
      const Estimate cand = apply_step(e, d);
      const double c = cost_at(s, use, cand, L, o.huber_chi2, theta);
      if (c <= cost) {
        settled = tiny || cost - c <= 1e-9 * cost;
        e = cand;
        theta_known = true;
        lambda = std::max(lambda * 0.1, 1e-9);
        break;
      }
      lambda *= 10;
      if (tiny || lambda > 1e12) {
        settled = true;  // no descent left: a minimum to machine precision
        lambda = std::min(lambda, 1e6);
        break;
      }
    }

    // 6. Variance components (Foerstner), from the residuals at the step's start.
    const Eigen::LDLT<Mat18> nl(N);
    const Mat18 Ninv = normal_inverse(nl);
    const double red = 6.0 * static_cast<double>(m) - 18.0;
    const double r_t = tr_t - Ninv.cwiseProduct(Mt).sum();
    const double r_o = tr_o - Ninv.cwiseProduct(Mo).sum();
    const double r_r = red - r_t - r_o;
    rep.redundancy_rot = r_r;
    rep.redundancy_trans = r_t;
    rep.redundancy_orient = r_o;
    // Converged when no component that carries weight (a redundancy share
    // of 1 % or more) changes by more than 0.2 %; a component heading for
    // zero changes by large factors while it no longer matters.
    double change = 0;
    if (o.estimate_noise && nl.info() == Eigen::Success && Ninv.allFinite()) {
      const double q_r = q_all - q_t - q_o;
      const double share = 0.05 * red;
      // A component that after the warm-up carries less than one degree of
      // freedom of the redundancy and still shrinks is not supported by the
      // data (its variance's relative standard deviation sqrt(2 / r_k)
      // exceeds 1): it goes to its floor and stays there. Otherwise it would
      // creep to zero linearly, moving the weights a little every iteration
      // (20-50 iterations more on simulated pose noise, where s_o is 0).
      const bool may_drop = it >= o.warmup_iterations;
      const auto update = [&](double v, double q, double rk, double floor, bool& dropped) {
        if (dropped || !(rk > 1e-9 * red) || !(q >= 0)) return v;
        if (may_drop && rk < kDropShare * red && q < rk) {
          dropped = true;
          change = 1.0;  // the others take over its share: not converged yet
          return floor;
        }
        // A minor component (under 20 % of the redundancy) heading for zero
        // converges linearly and slowly: the squared ratio halves the
        // iterations, with the same fixed point (q = r_k). Not for the major
        // ones: when the first rejection removes the gross outliers they
        // shrink by large factors, and squaring overshoots to a collapse.
        const double ratio = std::clamp(q / rk, 1e-2, 1e2);
        const bool accelerate = ratio < 1.0 && rk < 0.2 * red;
        const double nv = std::max(v * (accelerate ? ratio * ratio : ratio), floor);
        if (rk > share || nv > 2.0 * v) change = std::max(change, std::abs(nv / v - 1.0));
        return nv;
      };
      vr = update(vr, q_r, r_r, vr_floor, dropped_r);
      vt = update(vt, q_t, r_t, vt_floor, dropped_t);
      if (vo > 0) vo = update(vo, q_o, r_o, vr_floor, dropped_o);
    }
    const bool mask_stable = it > o.warmup_iterations && prev == use;
    prev = use;
    if (settled && change < 2e-3 && mask_stable) {
      rep.converged = true;
      break;
    }
  }
  rep.noise = {std::sqrt(vr), std::sqrt(vt), std::sqrt(vo)};
  return rep;
}

}  // namespace ovicut::calib
