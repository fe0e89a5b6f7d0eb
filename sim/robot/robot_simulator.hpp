#pragma once
// RobotSimulator: the robot side of the robot link (docs/robot-link.md), as a
// robot controller running OvicutLink.mod would speak it, over any
// hal::CanBus. Stepped by step(now); no threads, no sleeps, no allocation
// after construction.
//
// Motion: joint moves between targets (algo/kinematics/opw.hpp: IK nearest
// to the current joints) as synchronised trapezoids that honour every axis's
// speed and acceleration (algo/kinematics/trapezoid.hpp); paths along the
// tool positions at the model's Cartesian speed (speed_mm_s) and
// acceleration (accel_mm_s2), orientation slerped: from rest at the first
// waypoint to rest at the last, through each inner waypoint at the speed its
// zone allows (zone_mm: a blend arc tangent to both segments, taken at
// sqrt(accel * radius); zone 0 stops there); progress = waypoints passed.
// Transits (even path ids, the cutter off) run as the RAPID program moves
// them: kTransitSpeedFactor times the speed, the via-points (the inner
// points) at zone kTransitViaZoneMm.
// speed_scale > 1 runs every profile that much faster. Park (the model's park joints) is the safe zone. At
// standstill after every move and on RequestPose it reports the flange pose
// (FK, plus optional Gaussian noise). It watches the controller's heartbeat:
// silent past the timeout, it stops and (if it was moving) faults with
// ControllerHeartbeatLost, like the real controller's watchdog.
//
// Faults (inject_fault by name, fault_names() lists them):
//   heartbeat_stops  - the robot goes silent (no status, acks, poses); it still
//                      hears and obeys commands (Stop works)
//   command_refused  - every motion command is answered Refused
//   stop_mid_path    - a running path stops halfway with fault StoppedMidPath
//   fault_reported   - the robot reports a fault now (code Reported = 32) and
//                      stops; ResetFault clears it
//
// The blade in the carcass: from the start of a cut path's run (odd path ids
// are cuts, docs/robot-link.md) until its end or a Retract. Stopped there, the
// robot leaves only by Retract: a straight move of the tool along the cut's
// retract direction (its last waypoint minus the one before), as far, at
// retract_speed_scale of the path speed. Park and Sterilise retract first on
// their own; scan poses, calibration poses and paths are Refused.
#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "algo/base/pose.hpp"
#include "algo/kinematics/trapezoid.hpp"
#include "config/cell_config.hpp"
#include "drivers/robot_link/protocol.hpp"
#include "hal/can_bus.hpp"

namespace ovicut::sim {
namespace link = drivers::link;

struct RobotSimConfig {
  config::RobotLinkConfig link;
  config::RobotModelConfig model;
  std::vector<Pose> scan_poses;     // GoScanPose k: flange in the robot's base
  std::vector<Joints> calib_poses;  // GoCalibPose k: joints, rad
  Pose tool;                        // {U} in {E}: paths are tool poses
  Pose path_frame;                  // the paths' frame in the robot base ({O2} = base for the cutting robot)
  double default_joint_speed_rad_s = deg2rad(90);  // where model.joint_speed is 0
  double default_ramp_s = 0.5;                     // where model.joint_accel is 0: full speed in this time
  double speed_scale = 1.0;                        // > 1: faster than the model
  double noise_mm = 0, noise_deg = 0;              // reported-pose noise (standard deviations)
  // Reported-pose noise while standing at a calibration pose (GoCalibPose),
  // instead of noise_mm/noise_deg: the calibration's pose-noise model
  // (spec interfaces.md), from [calibration] noise_mm / noise_rot_deg.
  double calib_noise_mm = 0, calib_noise_deg = 0;
  std::uint64_t seed = 1;
  std::size_t max_waypoints = 400;
  double safe_zone_tol_rad = deg2rad(0.5);  // |q - park| per axis for "in safe zone"
  double retract_speed_scale = 0.25;        // Retract: this fraction of the path speed

  // The two robots of the cell, from its configuration.
  static RobotSimConfig scanning(const config::CellConfig& c);
  static RobotSimConfig cutting(const config::CellConfig& c);
};

class RobotSimulator {
 public:
  RobotSimulator(const RobotSimConfig& cfg, hal::CanBus& bus);

  void step(hal::Nanos now);

  static std::span<const std::string_view> fault_names();
  bool inject_fault(std::string_view name);  // false: unknown name
  void clear_faults();

  // Introspection for tests and the cell simulator.
  [[nodiscard]] const Joints& joints() const { return q_; }
  [[nodiscard]] const Pose& flange() const { return flange_; }
  [[nodiscard]] bool moving() const { return phase_ != Phase::Idle && phase_ != Phase::Dwell; }
  [[nodiscard]] bool in_safe_zone() const;
  [[nodiscard]] std::uint8_t fault_code() const { return fault_; }
  [[nodiscard]] bool controller_alive() const { return ctrl_alive_; }
  [[nodiscard]] bool path_loaded() const { return path_loaded_; }
  [[nodiscard]] int path_id() const { return path_id_; }
  [[nodiscard]] std::uint16_t progress() const { return progress_; }
  [[nodiscard]] std::uint64_t commands_executed() const { return executed_; }
  [[nodiscard]] std::uint64_t frames_rejected() const { return rejected_; }
  [[nodiscard]] std::uint64_t duplicates_seen() const { return duplicates_; }
  [[nodiscard]] link::RobotCommand last_command() const { return last_cmd_; }
  [[nodiscard]] std::int32_t last_arg() const { return last_arg_; }
  [[nodiscard]] hal::Nanos dwell_ns() const { return dwell_total_; }
  // What the plant monitor (sim/plant_monitor) sees of the robot itself.
  [[nodiscard]] bool silent() const { return fault_heartbeat_stops_; }  // heartbeat_stops injected
  [[nodiscard]] bool joint_moving() const { return phase_ == Phase::JointMove; }
  [[nodiscard]] bool on_path() const { return phase_ == Phase::PathApproach || phase_ == Phase::PathRun; }
  [[nodiscard]] bool blade_inside() const { return blade_in_; }
  [[nodiscard]] bool retracting() const { return phase_ == Phase::Retract; }
  // Motion commands other than Retract received with the blade in the carcass.
  [[nodiscard]] std::uint64_t moves_while_inside() const { return moves_inside_; }
  [[nodiscard]] std::uint64_t retracts() const { return retracts_; }
  // Accepted commands that move the robot (not Stop, ResetFault, RequestPose).
  [[nodiscard]] std::uint64_t motion_commands() const { return motion_commands_; }
  [[nodiscard]] link::RobotCommand last_motion_command() const { return last_motion_cmd_; }

 private:
  enum class Phase { Idle, JointMove, PathApproach, PathRun, Dwell, Retract };
  void handle(const hal::CanFrame& f);
  void on_command(const link::CommandFrame& m);
  link::AckResult execute(link::RobotCommand cmd, std::int32_t arg);
  void on_heartbeat(const link::ControllerHeartbeatFrame& m);
  void on_path_control(const link::PathControlFrame& m);
  void on_path_data(const link::PathDataFrame& m);
  bool start_joint_move(const Joints& target, Phase phase);
  void start_retract();
  Pose tcp() const;  // the tool in the path frame, from the flange
  void advance(hal::Nanos dt);
  void finish_motion();
  void halt(std::uint8_t fault);
  void send(const hal::CanFrame& f);
  void send_status();
  void send_pose();
  std::uint8_t status_bits() const;
  Pose path_flange(std::size_t i) const;
  void plan_path_speeds();  // vertex_v_: the speed allowed at each waypoint
  double speed_scale() const;
  double path_speed() const;  // mm/s of the loaded path: cut or transit
  int path_zone_mm() const;

  RobotSimConfig cfg_;
  hal::CanBus& bus_;
  link::LinkIds ids_;
  std::mt19937_64 rng_;
  hal::Nanos now_ = 0, next_status_ = 0, last_ctrl_hb_ = 0;
  bool started_ = false, ctrl_alive_ = false;
  std::uint8_t session_ = 0, ctrl_hb_counter_ = 0, status_counter_ = 0, last_status_bits_ = 0xFF;

  // Commands.
  std::uint8_t last_seq_ = 0, last_accepted_seq_ = 0;
  link::AckFrame last_ack_{};
  link::RobotCommand last_cmd_ = link::RobotCommand::None;
  std::int32_t last_arg_ = 0;
  std::uint64_t executed_ = 0, rejected_ = 0, duplicates_ = 0;
  std::uint64_t motion_commands_ = 0, moves_inside_ = 0, retracts_ = 0;
  bool blade_in_ = false, park_after_retract_ = false;
  Vec3 retract_from_{}, retract_to_{};
  Mat3 retract_R_ = Mat3::Identity();
  link::RobotCommand last_motion_cmd_ = link::RobotCommand::None;

  // Motion.
  Phase phase_ = Phase::Idle;
  Joints q_{}, q_from_{}, q_to_{};
  Pose flange_;
  hal::Nanos move_t_ = 0, move_T_ = 0;
  kin::Trapezoid move_profile_;  // joint moves (normalised) and the retract (mm)
  bool in_position_ = true, path_done_ = false, after_dwell_pending_ = false;
  std::uint8_t target_ = 0;
  hal::Nanos dwell_left_ = 0, dwell_total_ = 0, pending_dwell_ = 0;
  std::uint8_t fault_ = 0;
  bool fault_heartbeat_stops_ = false, fault_command_refused_ = false, fault_stop_mid_path_ = false;
  std::uint8_t pose_seq_ = 0;
  bool at_calib_pose_ = false;  // the last motion was a GoCalibPose

  // Path storage and the running path.
  std::vector<link::WireWaypoint> path_;  // reserved
  std::size_t path_n_ = 0;
  bool path_loaded_ = false;
  int path_id_ = -1;
  std::size_t seg_ = 0;
  double seg_s_ = 0;              // mm along the current segment
  double path_v_ = 0;             // mm/s now
  std::vector<double> vertex_v_;  // reserved: mm/s allowed at each waypoint
  std::uint16_t progress_ = 0;
  // Reception.
  bool rx_active_ = false, rx_broken_ = false;
  std::uint8_t rx_transfer_ = 0, rx_path_ = 0;
  std::uint16_t rx_count_ = 0;
  std::size_t rx_next_ = 0;
  link::PathAckFrame rx_last_ack_{};
  bool rx_acked_ = false;
};

}  // namespace ovicut::sim
