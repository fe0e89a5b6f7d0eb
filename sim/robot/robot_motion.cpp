// RobotSimulator's motion: trapezoidal joint moves between targets, paths
// along the tool positions at the model's Cartesian speed and acceleration
// with zone-limited corner speeds, halts and dwells. The link
// side is in robot_simulator.cpp (frames, commands) and
// robot_path_reception.cpp (path downloads).
#include <algorithm>
#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "drivers/robot_link/wire_pose.hpp"
#include "sim/robot/robot_simulator.hpp"

namespace ovicut::sim {

using namespace drivers::link;

Pose RobotSimulator::path_flange(std::size_t i) const {
  return cfg_.path_frame * from_wire(path_[i]) * cfg_.tool.inverse();
}

double RobotSimulator::speed_scale() const { return std::max(cfg_.speed_scale, 1e-6); }

// A cut (odd id) at the cut speed and zone; a transit (even id), the cutter
// off, as the RAPID program moves it (vTransit, its inner points the
// via-points at the via zone: config/cell_config.hpp).
double RobotSimulator::path_speed() const {
  const double v = std::max(cfg_.model.speed_mm_s, 1e-3) * speed_scale();
  return path_id_ % 2 == 0 ? config::kTransitSpeedFactor * v : v;
}
int RobotSimulator::path_zone_mm() const { return path_id_ % 2 == 0 ? config::kTransitViaZoneMm : cfg_.model.zone_mm; }

bool RobotSimulator::start_joint_move(const Joints& target, Phase phase) {
  q_from_ = q_;
  q_to_ = target;
  // Faster by k: speeds times k, accelerations times k^2 (the same profile in 1/k of the time).
  const double k = speed_scale();
  Joints v = cfg_.model.joint_speed, a = cfg_.model.joint_accel;
  for (std::size_t i = 0; i < 6; ++i) {
    v[i] *= k;
    a[i] *= k * k;
  }
  move_profile_ = kin::joint_move_profile(q_from_, q_to_, v, a);
  move_T_ = static_cast<hal::Nanos>(std::ceil(move_profile_.t_total * 1e9));
  move_t_ = 0;
  phase_ = phase;
  in_position_ = false;
  return true;
}

void RobotSimulator::plan_path_speeds() {
  // The speed each waypoint allows: 0 at the ends (and at a zone-0 corner),
  // through a blended corner the speed that keeps the blend arc's centripetal
  // acceleration within the model's; then backwards, what braking in time for
  // the next waypoint allows.
  const double k = speed_scale();
  const double vmax = path_speed();
  const double acc = std::max(cfg_.model.accel_mm_s2, 1e-3) * k * k;
  const double zone = path_zone_mm();
  const std::size_t n = path_n_;
  if (n == 0) return;
  for (std::size_t i = 0; i < n; ++i) vertex_v_[i] = vmax;
  vertex_v_[0] = 0;
  vertex_v_[n - 1] = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec3 u1 = from_wire(path_[i]).t - from_wire(path_[i - 1]).t;
    const Vec3 u2 = from_wire(path_[i + 1]).t - from_wire(path_[i]).t;
    const double l1 = u1.norm(), l2 = u2.norm();
    if (l1 < 1e-9 || l2 < 1e-9) continue;
    const double phi = std::acos(std::clamp(u1.dot(u2) / (l1 * l2), -1.0, 1.0));
    if (phi < 1e-6) continue;
    if (zone <= 0) {
      vertex_v_[i] = 0;
      continue;
    }
    // The zone is cut to half of either segment, as a robot controller does.
    const double z = std::min({zone, 0.5 * l1, 0.5 * l2});
    const double radius = z / std::tan(0.5 * phi);
    vertex_v_[i] = std::min(vmax, std::sqrt(acc * radius));
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    const double len = (from_wire(path_[i + 1]).t - from_wire(path_[i]).t).norm();
    vertex_v_[i] = std::min(vertex_v_[i], std::sqrt(vertex_v_[i + 1] * vertex_v_[i + 1] + 2.0 * acc * len));
  }
}

Pose RobotSimulator::tcp() const { return cfg_.path_frame.inverse() * flange_ * cfg_.tool; }

void RobotSimulator::start_retract() {
  // The cut's retract direction and length: its retract pose minus its last waypoint.
  Vec3 d = Vec3::Zero();
  if (path_n_ >= 2) d = from_wire(path_[path_n_ - 1]).t - from_wire(path_[path_n_ - 2]).t;
  const Pose t = tcp();
  retract_from_ = t.t;
  retract_to_ = t.t + d;
  retract_R_ = t.R;
  const double k = speed_scale();
  const double v = std::max(cfg_.model.speed_mm_s, 1e-3) * k * cfg_.retract_speed_scale;
  move_profile_ = kin::make_trapezoid(d.norm(), v, std::max(cfg_.model.accel_mm_s2, 1e-3) * k * k);
  move_T_ = static_cast<hal::Nanos>(std::ceil(move_profile_.t_total * 1e9));
  move_t_ = 0;
  phase_ = Phase::Retract;
  in_position_ = false;
  ++retracts_;
}

void RobotSimulator::halt(std::uint8_t fault) {
  if (phase_ == Phase::PathRun || phase_ == Phase::PathApproach) path_done_ = false;
  if (moving()) in_position_ = false;
  phase_ = Phase::Idle;
  after_dwell_pending_ = false;
  fault_ = fault;
}

void RobotSimulator::finish_motion() {
  phase_ = Phase::Idle;
  in_position_ = true;
  send_status();
  send_pose();
}

void RobotSimulator::advance(hal::Nanos dt) {
  switch (phase_) {
    case Phase::Idle:
      return;
    case Phase::Dwell:
      dwell_left_ -= dt;
      dwell_total_ += dt;
      if (dwell_left_ <= 0) finish_motion();
      return;
    case Phase::Retract: {
      move_t_ += dt;
      const double len = move_profile_.length;
      const double s =
          move_t_ >= move_T_ || len <= 0 ? 1.0 : kin::trapezoid_position(move_profile_, hal::ns_to_s(move_t_)) / len;
      flange_ =
          cfg_.path_frame * Pose{retract_R_, retract_from_ + s * (retract_to_ - retract_from_)} * cfg_.tool.inverse();
      if (s < 1.0) return;
      if (const auto ik = kin::inverse_nearest(cfg_.model.opw, cfg_.model.limits, flange_, q_)) q_ = ik->q;
      blade_in_ = false;
      if (park_after_retract_) {
        park_after_retract_ = false;
        start_joint_move(cfg_.model.park, Phase::JointMove);
        return;
      }
      finish_motion();
      return;
    }
    case Phase::JointMove:
    case Phase::PathApproach: {
      move_t_ += dt;
      const double s = move_t_ >= move_T_ ? 1.0 : kin::trapezoid_position(move_profile_, hal::ns_to_s(move_t_));
      for (std::size_t i = 0; i < 6; ++i) q_[i] = q_from_[i] + s * (q_to_[i] - q_from_[i]);
      flange_ = kin::forward(cfg_.model.opw, q_);
      if (s < 1.0) return;
      if (phase_ == Phase::PathApproach) {
        phase_ = Phase::PathRun;
        blade_in_ = path_id_ % 2 == 1;  // a cut: the blade enters the carcass
        progress_ = 1;                  // at waypoint 0
        return;
      }
      if (after_dwell_pending_) {
        after_dwell_pending_ = false;
        phase_ = Phase::Dwell;
        in_position_ = true;
        dwell_left_ = pending_dwell_;
        return;
      }
      finish_motion();
      return;
    }
    case Phase::PathRun: {
      // Sub-steps of at most 1 ms: accelerate toward the speed the next
      // waypoint allows from here (vertex_v_ and braking), never above it.
      const double acc = std::max(cfg_.model.accel_mm_s2, 1e-3) * speed_scale() * speed_scale();
      const double vmax = path_speed();
      double t_left = hal::ns_to_s(dt);
      while (t_left > 1e-12 && seg_ + 1 < path_n_) {
        const Pose a = from_wire(path_[seg_]), b = from_wire(path_[seg_ + 1]);
        const double len = (b.t - a.t).norm();
        const double rem = len - seg_s_;
        const double v_end = vertex_v_[seg_ + 1];
        const double h = std::min(t_left, 1e-3);
        // The speed at the step's end from which v_end can still be reached
        // by the waypoint: v1^2 = v_end^2 + 2 a (rem - (v0 + v1) h / 2).
        const double c = v_end * v_end + 2.0 * acc * std::max(rem, 0.0) - acc * h * path_v_;
        const double v_brake = c > 0 ? 0.5 * (-acc * h + std::sqrt(acc * acc * h * h + 4.0 * c)) : 0.0;
        const double v_new = std::max(std::min({path_v_ + acc * h, vmax, v_brake}), 0.0);
        const double ds = 0.5 * (path_v_ + v_new) * h;
        if (ds < rem - 1e-9) {
          seg_s_ += ds;
          path_v_ = v_new;
          t_left -= h;
          const double s = len > 0 ? seg_s_ / len : 1.0;
          const Quat qa(a.R), qb(b.R);
          Pose tcp{qa.slerp(s, qb).toRotationMatrix(), a.t + s * (b.t - a.t)};
          flange_ = cfg_.path_frame * tcp * cfg_.tool.inverse();
          continue;
        }
        t_left -= ds > 0 ? h * rem / ds : h;
        path_v_ = std::min(v_new, v_end);
        seg_s_ = 0;
        ++seg_;
        flange_ = path_flange(seg_);
        progress_ = static_cast<std::uint16_t>(seg_ + 1);
        if (fault_stop_mid_path_ && 2 * static_cast<std::size_t>(progress_) >= path_n_ && path_n_ > 1) {
          halt(static_cast<std::uint8_t>(FaultCode::StoppedMidPath));
          return;
        }
      }
      if (seg_ + 1 >= path_n_) {
        flange_ = path_flange(path_n_ - 1);
        if (const auto ik = kin::inverse_nearest(cfg_.model.opw, cfg_.model.limits, flange_, q_)) q_ = ik->q;
        progress_ = static_cast<std::uint16_t>(path_n_);
        path_done_ = true;
        blade_in_ = false;  // at the retract pose
        finish_motion();
      }
      return;
    }
  }
}

}  // namespace ovicut::sim
