#pragma once
// RobotLink: the controller side of the robot link (docs/robot-link.md) to one
// robot controller, over any hal::CanBus. A state machine stepped by the
// control cycle; every byte it needs is reserved at construction.
//
// Per step(now): read up to rx_frames_per_step frames and apply the fresh,
// well-formed ones (status, acks, flange pose, path acks; everything else is
// counted and dropped), send the heartbeat when due, resend an unacknowledged
// command after ack_timeout_ms (up to command_retries times), send the next
// path-download frames, and judge the heartbeat timeout. No allocation, no
// blocking, no exceptions.
//
// Safety rules it enforces (spec cell.md I1-I6 are the cell's; these are
// the link's share of them):
// - Every command but Stop passes CommandGate::permit() before its first
//   frame and again before every retry; a refusal keeps it off the bus.
//   Stop is never gated, preempts a pending command, and is always sent.
// - RunPath j is refused unless path j's download is Acked (the robot checks
//   the same on its side).
// - With the heartbeat lost (no fresh status frame within
//   heartbeat_timeout_ms, counted from the first step if none ever came),
//   status() reads "not ready, not in position, not in the safe zone, no
//   valid pose": unknown is never safe. Motion commands are refused.
//   heartbeat_lost() clears by itself when status frames return; the cell
//   latches the alarm (I6: a cut is never resumed by itself).
// Freshness: status frames must carry a newer counter (duplicates and
// reordered frames are dropped; after a silence longer than the timeout any
// counter is taken, so a restarted robot is heard again), acks must match the
// pending command's seq, command and session, pose and path-ack frames
// likewise. The session byte (1..255) tells the robot a new controller run
// began, so a restarted ovicut is not taken for a duplicate.
#include <cstdint>
#include <span>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "config/cell_config.hpp"
#include "drivers/driver_error.hpp"
#include "drivers/robot_link/protocol.hpp"
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"

namespace ovicut::drivers {

using link::RobotCommand;

class RobotLink;

// The cell's interlock table. Called synchronously from command() and on
// retries, on the control thread; must not block or allocate.
struct CommandGate {
  virtual ~CommandGate() = default;
  virtual bool permit(const RobotLink& link, RobotCommand cmd, int arg) = 0;
};

// A tool pose of {U} in {O2}: position in mm, unit quaternion (any sign).
struct PathPoint {
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
};

struct RobotStatus {
  bool valid = false;  // a fresh status frame within the heartbeat timeout
  bool ready = false, moving = false, in_position = false, in_safe_zone = false;
  bool path_done = false, fault = false, path_loaded = false, busy = false;
  std::uint8_t fault_code = 0;      // link::FaultCode or controller-specific (>= 32)
  std::uint8_t target = 0;          // pose index / path id of the robot's last motion
  std::uint16_t path_progress = 0;  // waypoints reached on the running/last path
  std::uint8_t robot_last_seq = 0;  // last command seq the robot accepted
  std::uint8_t last_acked_seq = 0;  // last command seq acknowledged to us (any result)
  hal::Nanos stamp = 0;             // arrival of the last status frame
  Pose flange;                      // {O}->{E}: reported at standstill, in the robot's base
  bool flange_valid = false;        // true only while standing still since the report
  std::uint8_t pose_seq = 0;
  hal::Nanos flange_stamp = 0;
};

enum class CommandState { Idle, Pending, Accepted, Refused, TimedOut };
enum class DownloadState { Idle, Sending, Acked, Rejected };

enum class LinkError {
  None,
  RefusedByGate,  // the interlocks said no
  Busy,           // a command is still awaiting its ack / a download is running
  NotConnected,   // heartbeat lost or never seen
  BadArgument,    // negative argument, bad path point
  PathNotAcked,   // RunPath j without an acknowledged download of j
  PathTooLong,    // more waypoints than reserved
  AckTimeout,     // no ack after all retries
  RobotRefused,   // the robot answered with a refusal (see last_ack_result())
  PathRejected,   // the robot refused the download (see path_result())
  SendFailed,     // the bus answered Error
};
[[nodiscard]] const char* to_string(LinkError e);

struct LinkCounters {
  std::uint64_t rx_frames = 0, rx_accepted = 0, rx_bad_crc = 0, rx_bad_format = 0, rx_bad_field = 0;
  std::uint64_t rx_stale = 0;    // duplicates, reordered, unmatched acks
  std::uint64_t rx_foreign = 0;  // not this link's ids, error frames
  std::uint64_t tx_frames = 0, tx_no_room = 0, tx_errors = 0;
  std::uint64_t retries = 0, heartbeat_losses = 0;
};

class RobotLink {
 public:
  // path_capacity: waypoints reserved (0: the config's default 400, see
  // CapacityConfig::max_waypoints_per_cut). `session`: 1..255, 0 derives it
  // from the first step's time. The bus and gate must outlive the link.
  // Constructing does no bus I/O; configure() (start-up, once) sets the
  // bus's receive filters and refuses a path capacity the wire cannot carry.
  // Until it succeeds the link is silent (step() does nothing).
  RobotLink(const config::RobotLinkConfig& cfg, hal::CanBus& bus, CommandGate& gate, std::size_t path_capacity = 0,
            std::uint8_t session = 0);
  Expected<void, DriverError> configure();
  [[nodiscard]] bool configured() const { return configured_; }

  void step(hal::Nanos now);

  // Queue and send a command now (Stop: always). False: refused, see last_error().
  bool command(RobotCommand cmd, int arg = 0);
  bool go_scan_pose(int k) { return command(RobotCommand::GoScanPose, k); }
  bool go_calib_pose(int k) { return command(RobotCommand::GoCalibPose, k); }
  bool run_path(int j) { return command(RobotCommand::RunPath, j); }
  bool park() { return command(RobotCommand::Park); }
  // Out of the carcass along the interrupted cut's retract direction (before any park).
  bool retract() { return command(RobotCommand::Retract); }
  bool sterilise(int dwell_ms) { return command(RobotCommand::Sterilise, dwell_ms); }
  bool stop() { return command(RobotCommand::Stop); }
  bool reset_fault() { return command(RobotCommand::ResetFault); }
  bool request_pose() { return command(RobotCommand::RequestPose); }

  // Start downloading path j (0..255) of 1..capacity tool poses; copied, so the
  // span may die after the call. False: busy, too long, bad point.
  bool download_path(int j, std::span<const PathPoint> points);
  [[nodiscard]] DownloadState download_state() const { return download_; }
  [[nodiscard]] int download_path_id() const { return path_id_; }
  [[nodiscard]] link::PathResult path_result() const { return path_result_; }
  [[nodiscard]] std::size_t path_capacity() const { return path_.size(); }

  [[nodiscard]] const RobotStatus& status() const { return status_; }
  [[nodiscard]] bool heartbeat_lost() const { return hb_lost_; }
  [[nodiscard]] CommandState command_state() const { return cmd_state_; }
  [[nodiscard]] RobotCommand pending_command() const { return cmd_.cmd; }
  [[nodiscard]] std::uint8_t last_seq() const { return cmd_.seq; }
  [[nodiscard]] link::AckResult last_ack_result() const { return ack_result_; }
  [[nodiscard]] LinkError last_error() const { return error_; }
  [[nodiscard]] const LinkCounters& counters() const { return counters_; }
  [[nodiscard]] const link::LinkIds& ids() const { return ids_; }
  [[nodiscard]] std::uint8_t session() const { return session_; }
  [[nodiscard]] hal::Nanos now() const { return now_; }

 private:
  bool fail(LinkError e) {
    error_ = e;
    return false;
  }
  bool transmit(const hal::CanFrame& f);
  bool send_command_frame();
  void handle(const hal::CanFrame& f);
  void on_status(const link::StatusFrame& m);
  void on_ack(const link::AckFrame& m);
  void on_pose(const link::PoseFrame& m);
  void on_path_ack(const link::PathAckFrame& m);
  void step_command();
  void step_download();
  void mark_lost();

  config::RobotLinkConfig cfg_;
  hal::CanBus& bus_;
  CommandGate& gate_;
  link::LinkIds ids_;
  std::uint8_t session_;
  hal::Nanos now_ = 0, start_ = 0, last_status_ = 0, next_hb_ = 0;
  bool configured_ = false, started_ = false, ever_status_ = false, hb_lost_ = false;
  std::size_t requested_capacity_ = 0;
  std::uint8_t hb_counter_ = 0, status_counter_ = 0;
  RobotStatus status_;
  LinkCounters counters_;
  LinkError error_ = LinkError::None;

  struct Pending {
    link::RobotCommand cmd = link::RobotCommand::None;
    std::int32_t arg = 0;
    std::uint8_t seq = 0;
    hal::Nanos sent_at = 0;
    int attempts = 0;     // frames sent
    bool unsent = false;  // the bus had no room: send on the next step
  } cmd_;
  std::uint8_t next_seq_ = 1;
  CommandState cmd_state_ = CommandState::Idle;
  link::AckResult ack_result_ = link::AckResult::Accepted;

  // Flange pose assembly (parts 0..7 in order).
  std::array<std::int32_t, link::kPoseParts> pose_parts_{};
  std::uint8_t pose_seq_ = 0, pose_next_part_ = 0, pose_done_seq_ = 0;

  // Path download.
  std::vector<link::WireWaypoint> path_;  // reserved capacity
  std::size_t path_n_ = 0;
  int path_id_ = -1;
  std::uint8_t transfer_ = 0;
  std::uint32_t path_crc_ = 0;
  std::size_t cursor_ = 0;  // 0: Begin, 1..n*7: data, n*7+1: End, then wait
  hal::Nanos end_sent_at_ = 0;
  int end_attempts_ = 0;
  DownloadState download_ = DownloadState::Idle;
  link::PathResult path_result_ = link::PathResult::Accepted;
};

}  // namespace ovicut::drivers
