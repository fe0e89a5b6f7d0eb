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
    case Phase::JointMove:
    case Phase::PathApproach: {
      move_t_ += dt;
      const double s = move_T_ > 0 ? std::min(1.0, static_cast<double>(move_t_) / static_cast<double>(move_T_)) : 1.0;
      for (std::size_t i = 0; i < 6; ++i) q_[i] = q_from_[i] + s * (q_to_[i] - q_from_[i]);
      flange_ = kin::forward(cfg_.model.opw, q_);
      if (s < 1.0) return;
      if (phase_ == Phase::PathApproach) {
        phase_ = Phase::PathRun;
        progress_ = 1;  // at waypoint 0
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
        finish_motion();
      }
      return;
    }
  }
}

}  // namespace ovicut::sim
