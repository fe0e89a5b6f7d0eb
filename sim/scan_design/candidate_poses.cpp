#include "sim/scan_design/candidate_poses.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"

namespace ovicut::sim {
namespace {

// Distance from a segment to a box (0 inside).
double segment_box_distance(const Vec3& a, const Vec3& b, const KeepOutBox& box) {
  // The distance is convex along the segment: a ternary search is exact enough.
  auto dist = [&](double s) {
    const Vec3 p = a + s * (b - a);
    const Vec3 d = (box.min - p).cwiseMax(p - box.max).cwiseMax(Vec3::Zero());
    return d.norm();
  };
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (dist(m1) < dist(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min({dist(0), dist(1), dist(0.5 * (lo + hi))});
}

}  // namespace

Pose scanner_pose_on_circle(const CandidateGrid& g, double azimuth_deg, double height_mm, double elevation_deg,
                            double standoff_mm, double roll_deg) {
  const double phi = deg2rad(azimuth_deg), el = deg2rad(elevation_deg);
  const double r = g.back_mm + standoff_mm;
  const Vec3 pos(g.centre_O2.x() + r * std::cos(phi), g.centre_O2.y() + r * std::sin(phi), height_mm);
  const Vec3 z(-std::cos(phi) * std::cos(el), -std::sin(phi) * std::cos(el), std::sin(el));
  const Vec3 down = (Vec3(0, 0, -1) - z * z.dot(Vec3(0, 0, -1))).normalized();
  Pose T;
  if (std::abs(roll_deg) < 45) {  // landscape: image y down
    T.R.col(1) = down;
    T.R.col(0) = down.cross(z);
  } else {  // portrait: image x down
    T.R.col(0) = down;
    T.R.col(1) = z.cross(down);
  }
  T.R.col(2) = z;
  T.t = pos;
  return T;
}

std::string keep_out_violation(const KeepOut& k, const Vec3& wrist, const Vec3& flange, const Vec3& scanner) {
  for (const auto& b : k.boxes) {
    if (segment_box_distance(wrist, flange, b) < k.clearance_mm ||
        segment_box_distance(flange, scanner, b) < k.clearance_mm)
      return b.name;
  }
  return {};
}

std::vector<Candidate> make_candidates(const config::CellConfig& cfg, const CandidateGrid& g, const KeepOut& k,
                                       CandidateCounts& counts) {
  const bool dflt = cfg.scan_robot.model.empty();
  const OpwParameters opw = dflt ? kin::irb1600_10_145_parameters() : cfg.scan_robot.opw;
  const JointLimits lim = dflt ? kin::irb1600_10_145_limits() : cfg.scan_robot.limits;
  const Pose Yinv = cfg.sim.true_Y.inverse();
  std::vector<Candidate> out;
  for (double z : g.height_mm)
    for (double d : g.standoff_mm)
      for (double az : g.azimuth_deg)
        for (double el : g.elevation_deg)
          for (double roll : g.roll_deg) {
            ++counts.generated;
            Candidate c;
            c.scanner_O2 = scanner_pose_on_circle(g, az, z, el, d, roll);
            c.pose.flange = cfg.sim.true_Y * c.scanner_O2 * cfg.sim.true_X.inverse();
            const auto ik = kin::inverse_nearest(opw, lim, c.pose.flange, cfg.scan_robot.park);
            if (!ik) {
              ++counts.unreachable;
              continue;
            }
            c.q = ik->q;
            const Vec3 wrist = Yinv.apply(kin::wrist_centre(opw, c.q));
            const Vec3 flange = Yinv.apply(c.pose.flange.t);
            if (!keep_out_violation(k, wrist, flange, c.scanner_O2.t).empty()) {
              ++counts.collides;
              continue;
            }
            c.height_mm = z;
            char buf[96];
            std::snprintf(buf, sizeof buf, "z%.0f az%+.0f el%+.0f d%.0f roll%.0f", z, az, el, d, roll);
            c.label = buf;
            out.push_back(c);
          }
  return out;
}

}  // namespace ovicut::sim
