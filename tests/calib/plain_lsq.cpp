#include "plain_lsq.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace ovicut::calib::test {
namespace {

Mat3 exp_map(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Vec3 log_map(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Estimate moved(const Estimate& e, const Eigen::VectorXd& d) {
  Estimate o = e;
  Pose* p[3] = {&o.X, &o.Y, &o.Z};
  for (int k = 0; k < 3; ++k) {
    p[k]->R = p[k]->R * exp_map(d.segment<3>(3 * k));
    p[k]->t += d.segment<3>(9 + 3 * k);
  }
  return o;
}

Eigen::VectorXd residuals(const std::vector<Sample>& s, const Estimate& e, double sr, double st) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(6 * s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Pose P = s[i].A * e.X * s[i].B;
    const Pose Q = e.Y * s[i].C * e.Z;
    const auto k = static_cast<Eigen::Index>(6 * i);
    r.segment<3>(k) = log_map(P.R.transpose() * Q.R) / sr;
    r.segment<3>(k + 3) = (Q.t - P.t) / st;
  }
  return r;
}

}  // namespace

Estimate plain_joint_lsq(const std::vector<Sample>& s, const Estimate& start, double sr, double st) {
  Estimate e = start;
  Eigen::VectorXd r = residuals(s, e, sr, st);
  double cost = r.squaredNorm(), lambda = 1e-3;
  const auto m = static_cast<Eigen::Index>(6 * s.size());
  for (int it = 0; it < 100; ++it) {
    Eigen::MatrixXd J(m, 18);
    for (int k = 0; k < 18; ++k) {
      const double h = k < 9 ? 1e-6 : 1e-4;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(18);
      d(k) = h;
      const Eigen::VectorXd rp = residuals(s, moved(e, d), sr, st);
      d(k) = -h;
      J.col(k) = (rp - residuals(s, moved(e, d), sr, st)) / (2 * h);
    }
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      Eigen::MatrixXd A = H;
      A.diagonal() *= 1 + lambda;
      const Eigen::VectorXd d = -A.ldlt().solve(g);
      const Estimate cand = moved(e, d);
      const Eigen::VectorXd rc = residuals(s, cand, sr, st);
      if (rc.squaredNorm() < cost) {
        const double gain = cost - rc.squaredNorm();
        e = cand;
        r = rc;
        cost = rc.squaredNorm();
        lambda = std::max(lambda * 0.1, 1e-12);
        accepted = true;
        if (gain < 1e-12 * cost) return e;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted) break;
  }
  return e;
}

void add_prediction(const std::vector<Sample>& s, const Estimate& e, Prediction& acc) {
  for (const Sample& x : s) {
    const Pose D = (x.A * e.X * x.B).inverse() * (e.Y * x.C * e.Z);
    const double deg = rad2deg(Eigen::AngleAxisd(D.R).angle());
    const double mm = D.t.norm();
    acc.mean_deg += deg;
    acc.mean_mm += mm;
    acc.rms_deg += deg * deg;
    acc.rms_mm += mm * mm;
    ++acc.n;
  }
}

Prediction finish_prediction(Prediction a) {
  const double n = static_cast<double>(a.n);
  return {a.mean_deg / n, a.mean_mm / n, std::sqrt(a.rms_deg / n), std::sqrt(a.rms_mm / n), a.n};
}

}  // namespace ovicut::calib::test
