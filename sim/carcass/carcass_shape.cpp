#include "sim/carcass/carcass_shape.hpp"

#include <algorithm>
#include <cmath>

namespace ovicut::sim::shape {
namespace {

// Fritsch-Carlson monotone cubic through (x[i], y[i]): no overshoot, so the
// body never bulges past its knots.
std::vector<double> monotone_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> m(n, 0.0), d(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) m[i] = (d[i - 1] * d[i] <= 0) ? 0.0 : 0.5 * (d[i - 1] + d[i]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (d[i] == 0) {
      m[i] = m[i + 1] = 0;
      continue;
    }
    const double a = m[i] / d[i], b = m[i + 1] / d[i], s = a * a + b * b;
    if (s > 9) {
      const double k = 3 / std::sqrt(s);
      m[i] = k * a * d[i];
      m[i + 1] = k * b * d[i];
    }
  }
  return m;
}

double hermite(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& m, double z) {
  std::size_t i = 0;
  while (i + 2 < x.size() && z > x[i + 1]) ++i;
  const double h = x[i + 1] - x[i], s = std::clamp((z - x[i]) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y[i] + (s3 - 2 * s2 + s) * h * m[i] + (-2 * s3 + 3 * s2) * y[i + 1] +
         (s3 - s2) * h * m[i + 1];
}

// Nearest point of the ellipse (a cos t, b sin t) to (px, py), both >= 0:
// the trig-free iteration of Sorensen ("0xfaded"), converged in a few steps.
void ellipse_nearest(double a, double b, double px, double py, double& ox, double& oy) {
  double tx = 0.70710678118654752, ty = tx;
  for (int it = 0; it < 6; ++it) {
    const double x = a * tx, y = b * ty;
    const double ex = (a * a - b * b) * tx * tx * tx / a, ey = (b * b - a * a) * ty * ty * ty / b;
    const double rx = x - ex, ry = y - ey, qx = px - ex, qy = py - ey;
    const double r = std::hypot(rx, ry), q = std::max(std::hypot(qx, qy), 1e-12);
    tx = std::clamp((qx * r / q + ex) / a, 0.0, 1.0);
    ty = std::clamp((qy * r / q + ey) / b, 0.0, 1.0);
    const double t = std::max(std::hypot(tx, ty), 1e-12);
    tx /= t;
    ty /= t;
  }
  ox = a * tx;
  oy = b * ty;
}

// Nearest point of the superellipse quadrant (a c^(2/e), b s^(2/e)) to
// (px, py), both >= 0: sampled, then refined by golden section.
void superellipse_nearest(double a, double b, double e, double px, double py, double& ox, double& oy) {
  auto at = [&](double th, double& x, double& y) {
    x = a * std::pow(std::cos(th), 2.0 / e);
    y = b * std::pow(std::sin(th), 2.0 / e);
  };
  auto d2 = [&](double th) {
    double x = 0, y = 0;
    at(th, x, y);
    return (x - px) * (x - px) + (y - py) * (y - py);
  };
  constexpr int kSamples = 48;
  const double step = 0.5 * kPi / kSamples;
  int best = 0;
  double bd = d2(0);
  for (int i = 1; i <= kSamples; ++i) {
    const double v = d2(i * step);
    if (v < bd) bd = v, best = i;
  }
  double lo = std::max(0.0, (best - 1) * step), hi = std::min(0.5 * kPi, (best + 1) * step);
  const double gr = 0.6180339887498949;
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = d2(x1), f2 = d2(x2);
  for (int k = 0; k < 40 && hi - lo > 1e-9; ++k) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - gr * (hi - lo), f1 = d2(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + gr * (hi - lo), f2 = d2(x2);
    }
  }
  at(f1 < f2 ? x1 : x2, ox, oy);
}

}  // namespace

bool clip_to_box(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t0, double& t1) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double a = (lo[k] - o[k]) * inv, b = (hi[k] - o[k]) * inv;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// ---- Loft -------------------------------------------------------------------

Loft::Loft(const std::vector<double>& z, const std::vector<Section>& s, double exponent) : e_(exponent) {
  std::vector<double> w(z.size()), b(z.size()), f(z.size()), x0(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    w[i] = s[i].half_width_mm;
    b[i] = s[i].back_mm;
    f[i] = s[i].belly_mm;
    x0[i] = s[i].spine_x_mm;
  }
  const auto mw = monotone_slopes(z, w), mb = monotone_slopes(z, b), mf = monotone_slopes(z, f);
  const auto mx = monotone_slopes(z, x0);
  top_ = z.back();
  const auto n = static_cast<std::size_t>(std::ceil(top_)) + 1;
  table_.resize(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double zi = std::min(static_cast<double>(i), top_);
    table_[i] =
        Row{hermite(z, w, mw, zi), hermite(z, b, mb, zi), hermite(z, f, mf, zi), 0, 0, 0, hermite(z, x0, mx, zi), 0};
  }
  double wmax = 0, bmax = 0, fmax = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(i + 1, n);
    const double dz = static_cast<double>(hi - lo);
    table_[i].dw = (table_[hi].w - table_[lo].w) / dz;
    table_[i].db = (table_[hi].b - table_[lo].b) / dz;
    table_[i].df = (table_[hi].f - table_[lo].f) / dz;
    table_[i].dx0 = (table_[hi].x0 - table_[lo].x0) / dz;
    if (i < n) {  // one-sided: the slope of the linear interpolation between rows
      const Row& q = table_[i + 1];
      const double m_here = std::min({table_[i].w, table_[i].b, table_[i].f}), m_next = std::min({q.w, q.b, q.f});
      slope_ = std::max({slope_, std::abs(q.w - table_[i].w), std::abs(q.b - table_[i].b), std::abs(q.f - table_[i].f),
                         std::abs(m_next - m_here), std::abs(q.x0 - table_[i].x0)});
    }
    wmax = std::max(wmax, table_[i].w);
    bmax = std::max(bmax, table_[i].b + std::max(0.0, table_[i].x0));
    fmax = std::max(fmax, table_[i].f - std::min(0.0, table_[i].x0));
  }
  box_min_ = Vec3(-fmax - 1, -wmax - 1, -1);
  box_max_ = Vec3(bmax + 1, wmax + 1, top_ + 1);
}

Loft::Row Loft::row(double z) const {
  const double zc = std::clamp(z, 0.0, top_);
  const auto i = std::min(static_cast<std::size_t>(zc), table_.size() - 2);
  const double s = zc - static_cast<double>(i);
  const Row& a = table_[i];
  const Row& b = table_[i + 1];
  auto l = [s](double p, double q) { return p + s * (q - p); };
  return Row{l(a.w, b.w),   l(a.b, b.b),   l(a.f, b.f),   l(a.dw, b.dw),
             l(a.db, b.db), l(a.df, b.df), l(a.x0, b.x0), l(a.dx0, b.dx0)};
}

Section Loft::section(double z) const {
  const Row r = row(z);
  return Section{r.w, r.b, r.f, r.x0};
}

double Loft::norm_e(double u, double v) const {
  if (e_ == 2.0) return std::sqrt(u * u + v * v);
  return std::pow(std::pow(std::abs(u), e_) + std::pow(std::abs(v), e_), 1.0 / e_);
}

double Loft::bound(const Vec3& p, double* g_out) const {
  const Row r = row(p.z());
  const double x = p.x() - r.x0;
  const double a = x >= 0 ? r.b : r.f;
  const double u = x / a, v = p.y() / r.w;
  // |.|_e <= |.|_2 for e >= 2: (norm - 1) * min semi-axis stays a lower bound.
  const double g = norm_e(u, v) - 1.0;
  if (g_out) *g_out = g;
  const double hs = g * std::min({r.w, r.b, r.f});
  return std::max({hs, -p.z(), p.z() - top_});
}

Vec3 Loft::normal(const Vec3& p) const {
  const Row r = row(p.z());
  const double x = p.x() - r.x0;
  const bool back = x >= 0;
  const double a = back ? r.b : r.f, da = back ? r.db : r.df;
  const double u = x / a, v = p.y() / r.w;
  const double rr = std::max(norm_e(u, v), 1e-12);
  const double hs = (rr - 1.0) * std::min({r.w, r.b, r.f});
  if (-p.z() >= hs && -p.z() >= p.z() - top_) return Vec3(0, 0, -1);
  if (p.z() - top_ >= hs) return Vec3(0, 0, 1);
  // dF/du, dF/dv of F = |(u, v)|_e; u = (x - x0(z)) / a(z), v = y / w(z).
  const double gu = (u < 0 ? -1.0 : 1.0) * std::pow(std::abs(u) / rr, e_ - 1.0);
  const double gv = (v < 0 ? -1.0 : 1.0) * std::pow(std::abs(v) / rr, e_ - 1.0);
  const Vec3 g(gu / a, gv / r.w, -gu * (u * da + r.dx0) / a - gv * v * r.dw / r.w);
  return g.normalized();
}

bool Loft::intersect(const Vec3& o, const Vec3& d, double t_min, double t_max, double& t_hit, Vec3& n) const {
  double t0 = t_min, t1 = t_max;
  if (!clip_to_box(o, d, box_min_, box_max_, t0, t1)) return false;
  double t = t0, g = 0;
  double h = bound(o + t * d, &g);
  const double dz = std::abs(d.z());
  for (int it = 0; it < 4096; ++it) {
    if (h < 1e-4) {
      t_hit = t;
      n = normal(o + t * d);
      return true;
    }
    // At least 0.1 mm: a grazing ray creeps otherwise; an overshoot is caught
    // by the sign change below (a chord thinner than that is missed: harmless).
    const double step = std::max(0.9 * h / (1.0 + slope_ * (1.0 + 2.0 * std::abs(g)) * dz), 0.1);
    const double tn = t + step;
    if (tn > t1) return false;
    double gn = 0;
    const double hn = bound(o + tn * d, &gn);
    if (hn < 0) {
      // The bound overshot into the solid: bisect [t, tn] (outside, inside).
      double lo = t, hi = tn;
      for (int k = 0; k < 50 && hi - lo > 1e-5; ++k) {
        const double mid = 0.5 * (lo + hi);
        (bound(o + mid * d) < 0 ? hi : lo) = mid;
      }
      t_hit = lo;
      n = normal(o + lo * d);
      return true;
    }
    t = tn;
    h = hn;
    g = gn;
  }
  return false;
}

double Loft::section_distance(double x, double y, double z) const {
  const Row r = row(z);
  x -= r.x0;
  const double ax = std::abs(x), ay = std::abs(y);
  const double a = x >= 0 ? r.b : r.f;
  double qx = 0, qy = 0;
  if (e_ == 2.0)
    ellipse_nearest(a, r.w, ax, ay, qx, qy);
  else
    superellipse_nearest(a, r.w, e_, ax, ay, qx, qy);
  const double dist = std::hypot(ax - qx, ay - qy);
  const bool inside = norm_e(x / a, y / r.w) < 1.0;
  return inside ? -dist : dist;
}

double Loft::signed_distance(const Vec3& p) const {
  const double zc = std::clamp(p.z(), 0.0, top_);
  const double s_here = section_distance(p.x(), p.y(), zc);
  const bool inside = s_here < 0 && p.z() >= 0 && p.z() <= top_;
  // Lateral surface: min over heights z' of the distance to the section's
  // curve there; the minimum lies within the distance found at z' = z.
  const double reach = std::abs(s_here) + std::abs(p.z() - zc) + 1.0;
  auto f = [&](double zz) {
    const double s = section_distance(p.x(), p.y(), zz);
    return std::hypot(p.z() - zz, s);
  };
  double lo = std::max(0.0, p.z() - reach), hi = std::min(top_, p.z() + reach);
  double best = std::min(f(lo), f(hi));
  if (hi > lo) {
    const double gr = 0.6180339887498949;
    double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = f(x1), f2 = f(x2);
    for (int k = 0; k < 36 && hi - lo > 1e-3; ++k) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - gr * (hi - lo);
        f1 = f(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + gr * (hi - lo);
        f2 = f(x2);
      }
    }
    best = std::min({best, f1, f2});
  }
  // The flat ends: the face when over it, else its rim (covered above).
  const double s0 = section_distance(p.x(), p.y(), 0.0), st = section_distance(p.x(), p.y(), top_);
  if (s0 <= 0) best = std::min(best, std::abs(p.z()));
  if (st <= 0) best = std::min(best, std::abs(p.z() - top_));
  return inside ? -best : best;
}

// ---- RoundCone ----------------------------------------------------------------

RoundCone::RoundCone(const Vec3& a, double ra, const Vec3& b, double rb, double z_cut)
    : a_(a), b_(b), ra_(ra), rb_(rb), z_cut_(z_cut) {
  box_min_ = (a - Vec3::Constant(ra)).cwiseMin(b - Vec3::Constant(rb)) - Vec3::Constant(1);
  box_max_ = (a + Vec3::Constant(ra)).cwiseMax(b + Vec3::Constant(rb)) + Vec3::Constant(1);
  box_max_.z() = std::min(box_max_.z(), z_cut + 1);
}

// Inigo Quilez's exact distance to the convex hull of two spheres.
double RoundCone::cone_distance(const Vec3& p) const {
  const Vec3 ba = b_ - a_;
  const double l2 = ba.squaredNorm(), rr = ra_ - rb_, a2 = l2 - rr * rr, il2 = 1.0 / l2;
  const Vec3 pa = p - a_;
  const double y = pa.dot(ba), z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2, z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : (rr < 0 ? -1.0 : 0.0)) * rr * rr * x2;
  const double sz = z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0), sy = y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0);
  if (sz * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb_;
  if (sy * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra_;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra_;
}

double RoundCone::signed_distance(const Vec3& p) const { return std::max(cone_distance(p), p.z() - z_cut_); }

Vec3 RoundCone::normal(const Vec3& p) const {
  const double e = 1e-4;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 q = p, r = p;
    q[k] += e;
    r[k] -= e;
    g[k] = signed_distance(q) - signed_distance(r);
  }
  return g.normalized();
}

bool RoundCone::intersect(const Vec3& o, const Vec3& d, double t_min, double t_max, double& t_hit, Vec3& n) const {
  double t0 = t_min, t1 = t_max;
  if (!clip_to_box(o, d, box_min_, box_max_, t0, t1)) return false;
  double t = t0;
  for (int it = 0; it < 128; ++it) {
    const double h = signed_distance(o + t * d);
    if (h < 1e-4) {
      t_hit = t;
      n = normal(o + t * d);
      return true;
    }
    t += h;
    if (t > t1) return false;
  }
  return false;
}

}  // namespace ovicut::sim::shape
