#include "sim/robot/robot_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "config/capacities.hpp"
#include "drivers/robot_link/wire_pose.hpp"

namespace ovicut::sim {

using namespace drivers::link;

namespace {
constexpr std::array<std::string_view, 4> kFaultNames{"heartbeat_stops", "command_refused", "stop_mid_path",
                                                      "fault_reported"};
}

RobotSimConfig RobotSimConfig::scanning(const config::CellConfig& c) {
  RobotSimConfig s;
  s.link = c.scan_link;
  s.model = c.scan_robot;
  for (const auto& p : c.scan.poses) s.scan_poses.push_back(p.flange);
  s.calib_poses = c.calibration.scan_robot_poses;
  s.calib_noise_mm = c.calibration.noise_mm;
  s.calib_noise_deg = c.calibration.noise_rot_deg;
  s.default_joint_speed_rad_s = deg2rad(c.sim.robot_speed_deg_s);
  s.seed = c.sim.seed * 2 + 1;
  s.max_waypoints = config::robot_path_points(c.capacity);
  return s;
}

RobotSimConfig RobotSimConfig::cutting(const config::CellConfig& c) {
  RobotSimConfig s;
  s.link = c.cut_link;
  s.model = c.cut_robot;
  s.calib_poses = c.calibration.cut_robot_poses;
  s.calib_noise_mm = c.calibration.noise_mm;
  s.calib_noise_deg = c.calibration.noise_rot_deg;
  s.tool = c.cutter.tool;
  s.default_joint_speed_rad_s = deg2rad(c.sim.robot_speed_deg_s);
  s.seed = c.sim.seed * 2 + 2;
  s.max_waypoints = config::robot_path_points(c.capacity);
  return s;
}

RobotSimulator::RobotSimulator(const RobotSimConfig& cfg, hal::CanBus& bus) : cfg_(cfg), bus_(bus), rng_(cfg.seed) {
  ids_.base = static_cast<std::uint32_t>(cfg.link.frame_base_id);
  ids_.node = static_cast<std::uint8_t>(cfg.link.node_id);
  for (double& v : cfg_.model.joint_speed)
    if (v <= 0) v = cfg_.default_joint_speed_rad_s;
  for (std::size_t i = 0; i < 6; ++i)
    if (cfg_.model.joint_accel[i] <= 0) cfg_.model.joint_accel[i] = cfg_.model.joint_speed[i] / cfg_.default_ramp_s;
  path_.resize(std::min<std::size_t>(std::max<std::size_t>(cfg.max_waypoints, 1), kMaxWaypointsOnWire));
  vertex_v_.resize(path_.size());
  q_ = cfg_.model.park;
  flange_ = kin::forward(cfg_.model.opw, q_);
  const hal::CanFilter filters[] = {{ids_.id(Function::Command), 0x7FF, false},
                                    {ids_.id(Function::ControllerHeartbeat), 0x7FF, false},
                                    {ids_.id(Function::PathControl), 0x7FF, false},
                                    {ids_.id(Function::PathData), 0x7FF, false}};
  bus_.set_filters(filters);
}

std::span<const std::string_view> RobotSimulator::fault_names() { return kFaultNames; }

bool RobotSimulator::inject_fault(std::string_view name) {
  if (name == "heartbeat_stops")
    fault_heartbeat_stops_ = true;
  else if (name == "command_refused")
    fault_command_refused_ = true;
  else if (name == "stop_mid_path")
    fault_stop_mid_path_ = true;
  else if (name == "fault_reported")
    halt(static_cast<std::uint8_t>(FaultCode::Reported));
  else
    return false;
  return true;
}

void RobotSimulator::clear_faults() { fault_heartbeat_stops_ = fault_command_refused_ = fault_stop_mid_path_ = false; }

bool RobotSimulator::in_safe_zone() const {
  if (moving()) return false;
  for (std::size_t i = 0; i < 6; ++i)
    if (std::abs(q_[i] - cfg_.model.park[i]) > cfg_.safe_zone_tol_rad) return false;
  return true;
}

// ---- transmit -------------------------------------------------------------------

void RobotSimulator::send(const hal::CanFrame& f) {
  if (fault_heartbeat_stops_) return;
  (void)bus_.send(f);  // a full bus loses the frame, as on a real controller
}

std::uint8_t RobotSimulator::status_bits() const {
  std::uint8_t b = 0;
  if (ctrl_alive_ && fault_ == 0) b |= status_bit::kReady;
  if (moving()) b |= status_bit::kMoving;
  if (!moving() && in_position_ && phase_ != Phase::Dwell) b |= status_bit::kInPosition;
  if (in_safe_zone()) b |= status_bit::kInSafeZone;
  if (path_done_) b |= status_bit::kPathDone;
  if (fault_ != 0) b |= status_bit::kFault;
  if (path_loaded_) b |= status_bit::kPathLoaded;
  if (phase_ != Phase::Idle) b |= status_bit::kBusy;
  return b;
}

void RobotSimulator::send_status() {
  StatusFrame m{status_counter_, status_bits(), fault_, last_accepted_seq_, target_, progress_};
  status_counter_ = static_cast<std::uint8_t>(status_counter_ + 1);
  last_status_bits_ = m.bits;
  send(encode(ids_, m));
}

void RobotSimulator::send_pose() {
  Pose p = flange_;
  const double noise_mm = at_calib_pose_ ? cfg_.calib_noise_mm : cfg_.noise_mm;
  const double noise_deg = at_calib_pose_ ? cfg_.calib_noise_deg : cfg_.noise_deg;
  if (noise_mm > 0 || noise_deg > 0) {
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec3 dt(n(rng_), n(rng_), n(rng_));
    const Vec3 dr(n(rng_), n(rng_), n(rng_));
    p.t += dt * noise_mm;
    const Vec3 rv = dr * deg2rad(noise_deg);
    if (rv.norm() > 0) p.R = p.R * Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  }
  const auto w = to_wire(p);
  if (!w) return;
  pose_seq_ = seq_next(pose_seq_);
  for (std::uint8_t k = 0; k < kElements; ++k) send(encode(ids_, PoseFrame{pose_seq_, k, (*w)[k]}));
  send(encode(ids_, PoseFrame{pose_seq_, 7, static_cast<std::int32_t>(crc32_waypoints(&*w, 1))}));
}

// ---- receive ----------------------------------------------------------------------

void RobotSimulator::handle(const hal::CanFrame& f) {
  const auto fn = ids_.function_of(f);
  if (!fn) return;
  bool ok = false;
  switch (*fn) {
    case Function::Command: {
      CommandFrame m;
      if ((ok = decode(f, ids_, m) == DecodeResult::Ok)) on_command(m);
      break;
    }
    case Function::ControllerHeartbeat: {
      ControllerHeartbeatFrame m;
      if ((ok = decode(f, ids_, m) == DecodeResult::Ok)) on_heartbeat(m);
      break;
    }
    case Function::PathControl: {
      PathControlFrame m;
      if ((ok = decode(f, ids_, m) == DecodeResult::Ok)) on_path_control(m);
      break;
    }
    case Function::PathData: {
      PathDataFrame m;
      if ((ok = decode(f, ids_, m) == DecodeResult::Ok)) on_path_data(m);
      break;
    }
    default:
      ok = true;
      break;  // our own kind of frames from another robot: not for us
  }
  if (!ok) ++rejected_;
}

void RobotSimulator::on_heartbeat(const ControllerHeartbeatFrame& m) {
  if (ctrl_alive_ && m.session == session_ && !seq_newer(m.counter, ctrl_hb_counter_)) {
    ++rejected_;  // a duplicate or a late one
    return;
  }
  if (m.session != session_) {
    session_ = m.session;
    last_seq_ = 0;  // a new controller run: its sequence numbers start afresh
  }
  ctrl_hb_counter_ = m.counter;
  last_ctrl_hb_ = now_;
  ctrl_alive_ = true;
}

void RobotSimulator::on_command(const CommandFrame& m) {
  if (m.session != session_) {
    // Commands of a controller whose heartbeat we have not heard are refused.
    send(encode(ids_, AckFrame{m.seq, m.cmd, AckResult::NotReady, m.session}));
    return;
  }
  if (last_seq_ != 0 && m.seq == last_seq_) {
    ++duplicates_;
    if (last_ack_.cmd == m.cmd) send(encode(ids_, last_ack_));  // re-ack, never re-execute
    return;
  }
  if (last_seq_ != 0 && !seq_newer(m.seq, last_seq_)) {
    ++rejected_;  // reordered: an older command arriving late
    return;
  }
  last_seq_ = m.seq;
  if (blade_in_ && is_motion(m.cmd) && m.cmd != RobotCommand::Retract) ++moves_inside_;
  const AckResult r = execute(m.cmd, m.arg);
  if (r == AckResult::Accepted) {
    last_accepted_seq_ = m.seq;
    ++executed_;
    last_cmd_ = m.cmd;
    last_arg_ = m.arg;
    if (m.cmd != RobotCommand::Stop && m.cmd != RobotCommand::ResetFault && m.cmd != RobotCommand::RequestPose) {
      ++motion_commands_;
      last_motion_cmd_ = m.cmd;
    }
  }
  last_ack_ = AckFrame{m.seq, m.cmd, r, m.session};
  send(encode(ids_, last_ack_));
  send_status();
}

AckResult RobotSimulator::execute(RobotCommand cmd, std::int32_t arg) {
  switch (cmd) {
    case RobotCommand::Stop:
      if (phase_ == Phase::PathRun || phase_ == Phase::PathApproach) path_done_ = false;
      if (moving()) in_position_ = false;
      phase_ = Phase::Idle;
      after_dwell_pending_ = false;
      return AckResult::Accepted;
    case RobotCommand::ResetFault:
      fault_ = 0;
      return AckResult::Accepted;
    case RobotCommand::RequestPose:
      if (moving()) return AckResult::Busy;
      send_pose();
      return AckResult::Accepted;
    default:
      break;
  }
  if (fault_ != 0) return AckResult::Faulted;
  if (!ctrl_alive_) return AckResult::NotReady;
  if (phase_ != Phase::Idle) return AckResult::Busy;
  if (fault_command_refused_) return AckResult::Refused;
  // The blade in the carcass: only a Retract (or a Park, which retracts first) leaves.
  if (blade_in_ &&
      (cmd == RobotCommand::GoScanPose || cmd == RobotCommand::GoCalibPose || cmd == RobotCommand::RunPath))
    return AckResult::Refused;
  at_calib_pose_ = cmd == RobotCommand::GoCalibPose;
  switch (cmd) {
    case RobotCommand::GoScanPose: {
      if (arg < 0 || static_cast<std::size_t>(arg) >= cfg_.scan_poses.size()) return AckResult::BadArgument;
      const auto ik =
          kin::inverse_nearest(cfg_.model.opw, cfg_.model.limits, cfg_.scan_poses[static_cast<std::size_t>(arg)], q_);
      if (!ik) return AckResult::BadArgument;
      target_ = static_cast<std::uint8_t>(arg);
      path_done_ = false;
      start_joint_move(ik->q, Phase::JointMove);
      return AckResult::Accepted;
    }
    case RobotCommand::GoCalibPose: {
      if (arg < 0 || static_cast<std::size_t>(arg) >= cfg_.calib_poses.size()) return AckResult::BadArgument;
      const Joints& q = cfg_.calib_poses[static_cast<std::size_t>(arg)];
      if (!cfg_.model.limits.contains(q)) return AckResult::BadArgument;
      target_ = static_cast<std::uint8_t>(arg);
      path_done_ = false;
      start_joint_move(q, Phase::JointMove);
      return AckResult::Accepted;
    }
    case RobotCommand::RunPath: {
      if (!path_loaded_ || arg != path_id_) return AckResult::NoPath;
      const auto ik = kin::inverse_nearest(cfg_.model.opw, cfg_.model.limits, path_flange(0), q_);
      if (!ik) return AckResult::BadArgument;
      target_ = static_cast<std::uint8_t>(arg);
      path_done_ = false;
      progress_ = 0;
      seg_ = 0;
      seg_s_ = 0;
      path_v_ = 0;
      plan_path_speeds();
      start_joint_move(ik->q, Phase::PathApproach);
      return AckResult::Accepted;
    }
    case RobotCommand::Park:
    case RobotCommand::Sterilise:
      if (cmd == RobotCommand::Sterilise) {
        pending_dwell_ = hal::ms_to_ns(arg);
        after_dwell_pending_ = true;
      }
      target_ = 0;
      path_done_ = false;
      if (blade_in_) {
        park_after_retract_ = true;  // the robot's own rule: out of the carcass first
        start_retract();
        return AckResult::Accepted;
      }
      start_joint_move(cfg_.model.park, Phase::JointMove);
      return AckResult::Accepted;
    case RobotCommand::Retract:
      path_done_ = false;
      if (blade_in_) {
        start_retract();
      } else {
        in_position_ = true;  // nothing to leave: done at once
      }
      return AckResult::Accepted;
    default:
      return AckResult::Unknown;
  }
}

void RobotSimulator::step(hal::Nanos now) {
  if (!started_) {
    started_ = true;
    now_ = now;
    next_status_ = now;
  }
  const hal::Nanos dt = now > now_ ? now - now_ : 0;
  now_ = std::max(now_, now);
  hal::CanFrame f;
  for (int i = 0; i < 512 && bus_.receive(f); ++i)
    if (!f.error && !f.rtr && !f.extended) handle(f);
  if (ctrl_alive_ && now_ - last_ctrl_hb_ > hal::ms_to_ns(cfg_.link.heartbeat_timeout_ms)) {
    ctrl_alive_ = false;
    if (moving()) halt(static_cast<std::uint8_t>(FaultCode::ControllerHeartbeatLost));
  }
  advance(dt);
  if (now_ >= next_status_ || status_bits() != last_status_bits_) {
    send_status();
    if (now_ >= next_status_) next_status_ = now_ + hal::ms_to_ns(cfg_.link.heartbeat_period_ms);
  }
}

}  // namespace ovicut::sim
