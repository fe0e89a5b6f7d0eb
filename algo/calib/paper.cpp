#include "algo/calib/paper.hpp"

#include <cmath>

#include "algo/calib/closed_form.hpp"
#include "algo/calib/refine.hpp"
#include "algo/calib/so3.hpp"

namespace ovicut::calib {
namespace {

PaperV add(const PaperV& a, const PaperV& b, double k) { return {a.X + k * b.X, a.Y + k * b.Y, a.Z + k * b.Z}; }
double dot(const PaperV& a, const PaperV& b) {
  return (a.X.array() * b.X.array()).sum() + (a.Y.array() * b.Y.array()).sum() + (a.Z.array() * b.Z.array()).sum();
}
double fro2(const PaperV& a) { return dot(a, a); }

// ||dV^T dG||_F for the 3 x 9 matrices [X Y Z]: block (j,k) of the 9 x 9
// product is dV_j^T dG_k.
double cross_norm(const PaperV& dv, const PaperV& dg) {
  const Mat3* a[3] = {&dv.X, &dv.Y, &dv.Z};
  const Mat3* b[3] = {&dg.X, &dg.Y, &dg.Z};
  double s = 0;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) s += (a[j]->transpose() * *b[k]).squaredNorm();
  return std::sqrt(s);
}

// Gradient of g_i (one sample, penalties included): the summand of Eq. (10).
PaperV grad_i(const Sample& s, const PaperV& v, const std::array<double, 4>& mu) {
  const Mat3 E = s.A.R * v.X * s.B.R - v.Y * s.C.R * v.Z;
  const Mat3 I = Mat3::Identity();
  PaperV g;
  g.X = 2 * mu[0] * s.A.R.transpose() * E * s.B.R.transpose() + 4 * mu[1] * (v.X * v.X.transpose() - I) * v.X;
  g.Y = -2 * mu[0] * E * v.Z.transpose() * s.C.R.transpose() + 4 * mu[2] * (v.Y * v.Y.transpose() - I) * v.Y;
  g.Z = -2 * mu[0] * s.C.R.transpose() * v.Y.transpose() * E + 4 * mu[3] * (v.Z * v.Z.transpose() - I) * v.Z;
  return g;
}

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double eq18_residual(SampleSpan s, const Estimate& e) {
  double sum = 0;
  for (const Sample& x : s) sum += ((x.A * e.X * x.B).matrix() - (e.Y * x.C * e.Z).matrix()).squaredNorm();
  return sum;
}

}  // namespace

double paper_objective(SampleSpan s, const PaperV& v, const std::array<double, 4>& mu) {
  const Mat3 I = Mat3::Identity();
  double data = 0;
  for (const Sample& x : s) data += (x.A.R * v.X * x.B.R - v.Y * x.C.R * v.Z).squaredNorm();
  return mu[0] * data / static_cast<double>(s.size()) + mu[1] * (v.X * v.X.transpose() - I).squaredNorm() +
         mu[2] * (v.Y * v.Y.transpose() - I).squaredNorm() + mu[3] * (v.Z * v.Z.transpose() - I).squaredNorm();
}

PaperV paper_gradient(SampleSpan s, const PaperV& v, const std::array<double, 4>& mu) {
  PaperV g{Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
  for (const Sample& x : s) g = add(g, grad_i(x, v, mu), 1.0);
  const double k = 1.0 / static_cast<double>(s.size());
  return {k * g.X, k * g.Y, k * g.Z};
}

std::size_t min_samples_paper(PaperInit init) {
  return init == PaperInit::ClosedForm ? kMinSamplesRobust : kMinSamplesPaperIdentity;
}

CalibOutcome solve_paper(SampleSpan s, const PaperOptions& opt) {
  const std::size_t n = s.size();
  if (n > kMaxSamples)
    return unexpected(make_error(CalibErrorCode::TooManySamples, "%zu samples, at most %zu", n, kMaxSamples));
  if (n < min_samples_paper(opt.init))
    return unexpected(make_error(CalibErrorCode::TooFewSamples, "%zu samples: method paper needs at least %zu", n,
                                 min_samples_paper(opt.init)));
  if (opt.m < 1 || !(opt.eta0 > 0) || opt.max_iterations < 1 || !(opt.tolerance >= 0))
    return unexpected(make_error(CalibErrorCode::InvalidOption, "paper: m, eta0 and the iteration cap must be > 0"));

  PaperV v{Mat3::Identity(), Mat3::Identity(), Mat3::Identity()};
  if (opt.init == PaperInit::ClosedForm) {
    const Rotations r = closed_form_rotations(s, {});
    v = {r.RX, r.RY, r.RZ};
  } else if (opt.init == PaperInit::Given) {
    v = {opt.given_RX, opt.given_RY, opt.given_RZ};
  }

  CalibResult res;
  res.method = Method::Paper;
  std::uint64_t rng = opt.seed;
  PaperV snap = v, snap_prev = v, mu_prev = v;
  double eta = opt.eta0;
  int epoch = 0;
  double gnorm = INFINITY;
  for (; epoch < opt.max_iterations; ++epoch) {
    const PaperV full = paper_gradient(s, snap, opt.mu);
    gnorm = std::sqrt(fro2(full));
    if (!std::isfinite(gnorm))
      return unexpected(make_error(CalibErrorCode::NumericalFailure,
                                   "paper: diverged at iteration %d (gradient norm not finite)", epoch));
    if (gnorm < opt.tolerance) {
      res.converged = true;
      break;
    }
    if (epoch > 0) {
      const PaperV dv = add(snap, snap_prev, -1.0);
      const PaperV dg = add(full, mu_prev, -1.0);
      const double den = opt.step == StepRule::Paper ? cross_norm(dv, dg) : std::fabs(dot(dv, dg));
      const double cand = fro2(dv) / den;
      if (std::isfinite(cand) && cand > 0) eta = cand;
    }
    PaperV w = snap;
    for (int t = 0; t < opt.m; ++t) {
      const std::size_t i = static_cast<std::size_t>(splitmix(rng) % n);
      const PaperV gi = grad_i(s[i], w, opt.mu);
      const PaperV gs = grad_i(s[i], snap, opt.mu);
      w = add(w, add(add(gi, gs, -1.0), full, 1.0), -eta);
    }
    snap_prev = snap;
    mu_prev = full;
    snap = w;
  }
  res.iterations = epoch;
  res.gradient_norm = gnorm;
  res.objective = paper_objective(s, snap, opt.mu);

  // Nearest orthogonal matrices, then the sign combinations of Eq. (17).
  const Mat3 OX = nearest_orthogonal(snap.X), OY = nearest_orthogonal(snap.Y), OZ = nearest_orthogonal(snap.Z);
  double best = INFINITY;
  for (int c = 0; c < 8; ++c) {
    Estimate e;
    e.X.R = (c & 1 ? -1.0 : 1.0) * OX;
    e.Y.R = (c & 2 ? -1.0 : 1.0) * OY;
    e.Z.R = (c & 4 ? -1.0 : 1.0) * OZ;
    if (e.X.R.determinant() <= 0 || e.Y.R.determinant() <= 0 || e.Z.R.determinant() <= 0) continue;
    if (!solve_translations(s, {}, e)) continue;
    const double r = eq18_residual(s, e);
    if (r < best) {
      best = r;
      res.est = e;
    }
  }
  if (!std::isfinite(best))
    return unexpected(make_error(CalibErrorCode::Degenerate,
                                 "degenerate sample set: the translations of Eqs. (14)-(16) are undetermined"));
  Mask use{};
  for (std::size_t i = 0; i < n; ++i) use[i] = true;
  auto fin = finish_result(s, use, opt.noise, res);
  if (!fin) return unexpected(fin.error());
  return res;
}

}  // namespace ovicut::calib
