#include "ml_reference.hpp"

#include <Eigen/Cholesky>
#include <vector>

#include "algo/calib/residual_model.hpp"
#include "algo/calib/so3.hpp"

namespace ovicut::calib {
namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Vec18r = Eigen::Matrix<double, 18, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

struct Truth {
  Pose A, C;
};

Pose moved(const Pose& p, const Vec12& l, int off) {
  return Pose{p.R * so3_exp(l.segment<3>(off)), p.t + l.segment<3>(off + 3)};
}

void pose_res(const Pose& est, const Pose& meas, const NoiseModel& nm, Vec18r& r, int off) {
  r.segment<3>(off) = so3_log(est.R.transpose() * meas.R) / nm.rot_rad;
  r.segment<3>(off + 3) = (meas.t - est.t) / nm.trans_mm;
}

Vec18r residual(const Sample& m, const Truth& t, const Estimate& e, const Vec12& l, const NoiseModel& nm) {
  const Pose A = moved(t.A, l, 0), C = moved(t.C, l, 6);
  const Pose B = e.X.inverse() * A.inverse() * e.Y * C * e.Z;
  Vec18r r;
  pose_res(A, m.A, nm, r, 0);
  pose_res(B, m.B, nm, r, 6);
  pose_res(C, m.C, nm, r, 12);
  return r;
}

double total_cost(SampleSpan s, const std::vector<Truth>& t, const Estimate& e, const NoiseModel& nm) {
  double c = 0;
  for (std::size_t i = 0; i < s.size(); ++i) c += residual(s[i], t[i], e, Vec12::Zero(), nm).squaredNorm();
  return c;
}

}  // namespace

MlReport ml_reference(SampleSpan s, const Estimate& start, const NoiseModel& nm, int max_iter) {
  const std::size_t n = s.size();
  std::vector<Truth> tr(n);
  for (std::size_t i = 0; i < n; ++i) tr[i] = {s[i].A, s[i].C};
  Estimate e = start;
  double cost = total_cost(s, tr, e, nm);
  double lambda = 1e-3;
  std::vector<Mat12> Hll(n);
  std::vector<Eigen::Matrix<double, 18, 12>> Hgl(n);
  std::vector<Vec12> gl(n);
  MlReport rep;
  for (int it = 0; it < max_iter; ++it) {
    rep.iterations = it + 1;
    Mat18 Hgg = Mat18::Zero();
    Vec18 gg = Vec18::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec18r r0 = residual(s[i], tr[i], e, Vec12::Zero(), nm);
      Eigen::Matrix<double, 18, 18> Jg;
      Eigen::Matrix<double, 18, 12> Jl;
      for (int k = 0; k < 18; ++k) {
        const double h = k < 9 ? 1e-7 : 1e-5;
        Vec18 d = Vec18::Zero();
        d(k) = h;
        const Vec18r rp = residual(s[i], tr[i], apply_step(e, d), Vec12::Zero(), nm);
        d(k) = -h;
        const Vec18r rm = residual(s[i], tr[i], apply_step(e, d), Vec12::Zero(), nm);
        Jg.col(k) = (rp - rm) / (2 * h);
      }
      for (int k = 0; k < 12; ++k) {
        const double h = (k % 6) < 3 ? 1e-7 : 1e-5;
        Vec12 d = Vec12::Zero();
        d(k) = h;
        const Vec18r rp = residual(s[i], tr[i], e, d, nm);
        d(k) = -h;
        const Vec18r rm = residual(s[i], tr[i], e, d, nm);
        Jl.col(k) = (rp - rm) / (2 * h);
      }
      Hgg += Jg.transpose() * Jg;
      gg += Jg.transpose() * r0;
      Hll[i] = Jl.transpose() * Jl;
      Hgl[i] = Jg.transpose() * Jl;
      gl[i] = Jl.transpose() * r0;
    }
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      Mat18 S = Hgg;
      S.diagonal() *= (1 + lambda);
      Vec18 rhs = -gg;
      std::vector<Eigen::LDLT<Mat12>> fac(n);
      for (std::size_t i = 0; i < n; ++i) {
        Mat12 H = Hll[i];
        H.diagonal() *= (1 + lambda);
        fac[i].compute(H);
        S -= Hgl[i] * fac[i].solve(Hgl[i].transpose());
        rhs += Hgl[i] * fac[i].solve(gl[i]);
      }
      const Vec18 dg = S.ldlt().solve(rhs);
      const Estimate e2 = apply_step(e, dg);
      std::vector<Truth> tr2(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec12 dl = -fac[i].solve(gl[i] + Hgl[i].transpose() * dg);
        tr2[i] = {moved(tr[i].A, dl, 0), moved(tr[i].C, dl, 6)};
      }
      const double c2 = total_cost(s, tr2, e2, nm);
      if (c2 < cost) {
        const double gain = cost - c2;
        e = e2;
        tr.swap(tr2);
        cost = c2;
        lambda = std::max(lambda * 0.2, 1e-9);
        accepted = true;
        if (gain < 1e-10 * cost) {
          rep.est = e;
          rep.cost = cost;
          return rep;
        }
      } else {
        lambda *= 10;
      }
    }
    if (!accepted) break;
  }
  rep.est = e;
  rep.cost = cost;
  return rep;
}

}  // namespace ovicut::calib
