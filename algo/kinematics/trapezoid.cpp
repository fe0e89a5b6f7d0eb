#include "algo/kinematics/trapezoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ovicut::kin {

Trapezoid make_trapezoid(double length, double v, double a) {
  Trapezoid p;
  p.length = std::max(length, 0.0);
  p.accel = a;
  if (p.length == 0.0) return p;
  // Full speed needs v^2 / a of the length (half to reach it, half to stop).
  if (p.length >= v * v / a) {
    p.v_peak = v;
    p.t_accel = v / a;
    p.t_total = p.length / v + v / a;
  } else {
    p.v_peak = std::sqrt(p.length * a);
    p.t_accel = p.v_peak / a;
    p.t_total = 2.0 * p.t_accel;
  }
  return p;
}

double trapezoid_position(const Trapezoid& p, double t) {
  if (t <= 0.0 || p.t_total <= 0.0) return 0.0;
  if (t >= p.t_total) return p.length;
  if (t < p.t_accel) return 0.5 * p.accel * t * t;
  const double d_acc = 0.5 * p.accel * p.t_accel * p.t_accel;
  const double t_dec = p.t_total - p.t_accel;
  if (t < t_dec) return d_acc + p.v_peak * (t - p.t_accel);
  const double r = p.t_total - t;
  return p.length - 0.5 * p.accel * r * r;
}

double trapezoid_speed(const Trapezoid& p, double t) {
  if (t <= 0.0 || t >= p.t_total) return 0.0;
  if (t < p.t_accel) return p.accel * t;
  if (t < p.t_total - p.t_accel) return p.v_peak;
  return p.accel * (p.t_total - t);
}

Trapezoid joint_move_profile(const Joints& a, const Joints& b, const Joints& speed, const Joints& accel) {
  double v = std::numeric_limits<double>::infinity(), acc = v;
  bool moves = false;
  for (std::size_t i = 0; i < 6; ++i) {
    const double d = std::abs(b[i] - a[i]);
    if (d == 0.0) continue;
    moves = true;
    if (!(speed[i] > 0.0) || !(accel[i] > 0.0)) {
      Trapezoid p;
      p.length = 1.0;
      p.t_total = std::numeric_limits<double>::infinity();
      return p;
    }
    v = std::min(v, speed[i] / d);
    acc = std::min(acc, accel[i] / d);
  }
  if (!moves) return Trapezoid{};
  return make_trapezoid(1.0, v, acc);
}

}  // namespace ovicut::kin
