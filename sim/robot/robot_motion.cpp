// RobotSimulator's motion: joint moves between targets, cut paths along the
// tool positions at the model's Cartesian speed, halts and dwells. The link
// side (frames, commands, path downloads) is in robot_simulator.cpp.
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

bool RobotSimulator::start_joint_move(const Joints& target, Phase phase) {
  q_from_ = q_;
  q_to_ = target;
  const double t = kin::motion_time_s(q_from_, q_to_, cfg_.model.joint_speed) / std::max(cfg_.speed_scale, 1e-6);
  move_T_ = static_cast<hal::Nanos>(t * 1e9);
  move_t_ = 0;
  phase_ = phase;
  in_position_ = false;
  return true;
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
  const double v = std::max(cfg_.model.speed_mm_s, 1e-3) * cfg_.speed_scale * cfg_.retract_speed_scale;
  move_T_ = static_cast<hal::Nanos>(d.norm() / v * 1e9);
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
      const double s = move_T_ > 0 ? std::min(1.0, static_cast<double>(move_t_) / static_cast<double>(move_T_)) : 1.0;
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
      const double s = move_T_ > 0 ? std::min(1.0, static_cast<double>(move_t_) / static_cast<double>(move_T_)) : 1.0;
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
      double d = std::max(cfg_.model.speed_mm_s, 1e-3) * cfg_.speed_scale * hal::ns_to_s(dt);
      while (seg_ + 1 < path_n_) {
        const Pose a = from_wire(path_[seg_]), b = from_wire(path_[seg_ + 1]);
        const double len = (b.t - a.t).norm();
        if (seg_s_ + d < len) {
          seg_s_ += d;
          const double s = len > 0 ? seg_s_ / len : 1.0;
          const Quat qa(a.R), qb(b.R);
          Pose tcp{qa.slerp(s, qb).toRotationMatrix(), a.t + s * (b.t - a.t)};
          flange_ = cfg_.path_frame * tcp * cfg_.tool.inverse();
          break;
        }
        d -= len - seg_s_;
        seg_s_ = 0;
        ++seg_;
        progress_ = static_cast<std::uint16_t>(seg_ + 1);
        if (fault_stop_mid_path_ && 2 * static_cast<std::size_t>(progress_) >= path_n_ && path_n_ > 1) {
          flange_ = path_flange(seg_);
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
