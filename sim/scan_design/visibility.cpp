#include "sim/scan_design/visibility.hpp"

#include <cmath>
#include <limits>

namespace ovicut::sim {

double view_spacing(const ViewCheck& v, const CarcassModel& carcass, const Pose& T_O2_S, const CoverageTarget& t) {
  constexpr double kNo = std::numeric_limits<double>::infinity();
  const Vec3 ray = t.p - T_O2_S.t;
  const double d = ray.norm();
  if (d < v.scanner.range_min_mm || d > v.scanner.range_max_mm) return kNo;
  const Vec3 dir = ray / d;
  const Vec3 s = T_O2_S.R.transpose() * dir;
  if (s.z() <= 0) return kNo;
  if (std::abs(std::atan2(s.x(), s.z())) > 0.5 * deg2rad(v.scanner.fov_h_deg)) return kNo;
  if (std::abs(std::atan2(s.y(), s.z())) > 0.5 * deg2rad(v.scanner.fov_v_deg)) return kNo;
  const double cos_inc = -dir.dot(t.n);
  if (cos_inc < std::cos(deg2rad(v.sim.scanner_max_incidence_deg))) return kNo;
  const double step = v.sim.point_spacing_mm / std::max(v.scanner.working_distance_mm, 1.0);
  double hit = 0;
  Vec3 n;
  if (!carcass.intersect(T_O2_S.t, dir, hit, n)) return kNo;
  if (hit < d - 2.0) return kNo;  // the first surface on the ray is not the target's
  return step * d / cos_inc;
}

bool sees(const ViewCheck& v, const CarcassModel& carcass, const Pose& T_O2_S, const CoverageTarget& t) {
  return view_spacing(v, carcass, T_O2_S, t) <= t.max_spacing_mm;
}

}  // namespace ovicut::sim
