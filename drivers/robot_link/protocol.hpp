#pragma once
// The robot link's frames: identifiers, layouts, encoders and decoders
// (docs/robot-link.md is the reference; this header and that page agree).
// Pure functions, shared by the controller side (RobotLink) and the robot
// side (sim/robot/RobotSimulator; the RAPID module mirrors them).
//
// Every frame: classic CAN, 11-bit id, dlc 8, no RTR. Byte 7 is a CRC-8
// (crc.hpp) over the id (2 bytes, big-endian) and bytes 0..6, so a corrupted
// frame, or a good payload under a wrong id, is refused. Multi-byte fields are
// little-endian. Reserved bytes are zero and checked. The id is
//   base + 16 * function + node        (node 1..15, base default 0x100)
// so one CAN bus carries up to 15 robots and the lower functions win
// arbitration: a Command (Stop) beats every other frame of the link.
//
// Decoders check, in order: the frame is ours (id), its format (dlc 8, not
// extended/RTR/error), the CRC-8, then every field's range; a frame failing
// any check is refused whole (DecodeResult says why), the output untouched.
// Freshness (duplicates, reordering) is the state machines' job: sequence
// numbers and counters are carried here, judged there.
#include <array>
#include <cstdint>
#include <optional>

#include "hal/can_bus.hpp"

namespace ovicut::drivers::link {

enum class Function : std::uint8_t {
  Command = 0,              // controller -> robot
  Ack = 1,                  // robot -> controller
  Status = 2,               // robot -> controller, also the robot's heartbeat
  ControllerHeartbeat = 3,  // controller -> robot
  PathControl = 4,          // controller -> robot: begin / end / abort a path download
  PathAck = 5,              // robot -> controller
  Pose = 6,                 // robot -> controller: flange pose, 8 frames
  PathData = 7,             // controller -> robot: one waypoint element per frame
};

struct LinkIds {
  std::uint32_t base = 0x100;
  std::uint8_t node = 1;
  [[nodiscard]] constexpr std::uint32_t id(Function f) const {
    return base + 16u * static_cast<std::uint32_t>(f) + node;
  }
  [[nodiscard]] std::optional<Function> function_of(const hal::CanFrame& f) const;
  // base + 0x7F must fit 11 bits, node 1..15.
  [[nodiscard]] constexpr bool valid() const { return base + 0x7Fu <= 0x7FFu && node >= 1 && node <= 15; }
};

enum class RobotCommand : std::uint8_t {
  None = 0,
  GoScanPose = 1,   // arg k: index of the configured scan pose, 0-based
  GoCalibPose = 2,  // arg k: index of the configured calibration pose, 0-based
  RunPath = 3,      // arg j: id of the downloaded, acknowledged path
  Park = 4,         // go to the park pose (in the safe zone)
  Sterilise = 5,    // arg: dwell in ms at the steriliser (the park position)
  Stop = 6,         // stop at once (a path is abandoned); always accepted
  ResetFault = 7,   // acknowledge a fault after its cause is gone
  RequestPose = 8,  // send the flange pose now (at standstill)
  Retract = 9,      // leave the carcass along the interrupted cut's retract direction, at reduced speed
};
constexpr int kMaxCommandCode = 9;
[[nodiscard]] const char* to_string(RobotCommand c);
[[nodiscard]] constexpr bool is_motion(RobotCommand c) {
  return c == RobotCommand::GoScanPose || c == RobotCommand::GoCalibPose || c == RobotCommand::RunPath ||
         c == RobotCommand::Park || c == RobotCommand::Sterilise || c == RobotCommand::Retract;
}

enum class AckResult : std::uint8_t {
  Accepted = 0,
  Busy = 1,
  NotReady = 2,
  BadArgument = 3,
  Faulted = 4,
  NoPath = 5,
  Unknown = 6,
  Refused = 7,
};
constexpr int kMaxAckResult = 7;

enum class FaultCode : std::uint8_t {
  None = 0,
  ControllerHeartbeatLost = 1,  // the robot's watchdog on our heartbeat stopped it
  StoppedMidPath = 2,           // a path was interrupted on the robot side
  MotionSupervision = 3,        // collision / motion supervision
  Unreachable = 4,              // target out of reach or limits
  RobotEStop = 5,               // the robot's own safety chain
  PathError = 6,                // a path could not be run
  Reported = 32,                // a controller error code (>= 32: controller-specific)
};

// Status word (Status byte 1).
namespace status_bit {
constexpr std::uint8_t kReady = 1u << 0;  // auto mode, motors on, program running, no fault
constexpr std::uint8_t kMoving = 1u << 1;
constexpr std::uint8_t kInPosition = 1u << 2;  // standing at the last commanded target
constexpr std::uint8_t kInSafeZone = 1u << 3;  // at the park pose: out of the other robot's way
constexpr std::uint8_t kPathDone = 1u << 4;    // the last RunPath reached its end
constexpr std::uint8_t kFault = 1u << 5;       // see fault_code
constexpr std::uint8_t kPathLoaded = 1u << 6;  // an acknowledged path is held
constexpr std::uint8_t kBusy = 1u << 7;        // executing a command (moving or dwelling)
}  // namespace status_bit

struct CommandFrame {
  std::uint8_t seq = 0;  // 1..255, wraps to 1
  RobotCommand cmd = RobotCommand::None;
  std::uint8_t session = 0;  // 1..255: the controller's session (see ControllerHeartbeat)
  std::int32_t arg = 0;
};
struct AckFrame {
  std::uint8_t seq = 0;
  RobotCommand cmd = RobotCommand::None;
  AckResult result = AckResult::Accepted;
  std::uint8_t session = 0;
};
struct StatusFrame {
  std::uint8_t counter = 0;     // +1 per frame sent
  std::uint8_t bits = 0;        // status_bit
  std::uint8_t fault_code = 0;  // 0 iff the fault bit is clear
  std::uint8_t last_seq = 0;    // last command seq accepted (0: none)
  std::uint8_t target = 0;      // scan/calib pose index or path id of the last motion
  std::uint16_t progress = 0;   // waypoints of the running/last path reached
};
struct ControllerHeartbeatFrame {
  std::uint8_t counter = 0;
  std::uint8_t session = 0;  // 1..255
  std::uint8_t flags = 0;    // bit 0: controller healthy (motion permitted in principle)
};

enum class PathOp : std::uint8_t { Begin = 1, End = 2, Abort = 3 };
struct PathControlFrame {
  PathOp op = PathOp::Begin;
  std::uint8_t transfer = 0;  // 1..255, +1 per download
  std::uint8_t path = 0;      // path id j
  std::uint16_t count = 0;    // Begin: waypoints (1..kMaxWaypointsOnWire)
  std::uint32_t crc = 0;      // End: CRC-32 of the path's bytes
};

enum class PathResult : std::uint8_t {
  Accepted = 0,
  CrcMismatch = 1,
  CountMismatch = 2,
  Sequence = 3,
  Capacity = 4,
  Busy = 5,
  NoBegin = 6,
};
constexpr int kMaxPathResult = 6;
struct PathAckFrame {
  std::uint8_t transfer = 0;
  std::uint8_t path = 0;
  PathResult result = PathResult::Accepted;
  std::uint32_t crc = 0;  // the robot's CRC-32 of what it received
};

// A waypoint or pose on the wire: x, y, z in micrometres, then the unit
// quaternion w, x, y, z (scalar first, w >= 0) times kQuatScale.
constexpr int kElements = 7;
constexpr double kQuatScale = 1e9;
constexpr std::int32_t kQuatMax = 1'000'001'000;  // |q_i| <= 1 plus rounding
using WireWaypoint = std::array<std::int32_t, kElements>;
constexpr int kMaxWaypointsOnWire = 8191;  // 13 bits of PathData's index

struct PathDataFrame {
  std::uint16_t waypoint = 0;  // 0..8190
  std::uint8_t element = 0;    // 0..6
  std::int32_t value = 0;
  std::uint8_t transfer = 0;
};
struct PoseFrame {
  std::uint8_t pose_seq = 0;  // +1 per pose reported (1..255)
  std::uint8_t part = 0;      // 0..6: elements; 7: CRC-32 of parts 0..6's values
  std::int32_t value = 0;     // part 7: the CRC's bits
};
constexpr int kPoseParts = 8;

enum class DecodeResult { Ok, NotOurs, BadFormat, BadCrc, BadField };

// Encoders: a complete frame (id, dlc 8, CRC-8) ready to send.
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const CommandFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const AckFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const StatusFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const ControllerHeartbeatFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const PathControlFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const PathAckFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const PathDataFrame& m);
[[nodiscard]] hal::CanFrame encode(const LinkIds& ids, const PoseFrame& m);

[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, CommandFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, AckFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, StatusFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, ControllerHeartbeatFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PathControlFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PathAckFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PathDataFrame& out);
[[nodiscard]] DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PoseFrame& out);

// The CRC-32 of a path or pose: each element as 4 bytes little-endian, in order.
[[nodiscard]] std::uint32_t crc32_waypoints(const WireWaypoint* w, std::size_t n);

// Serial-number arithmetic on 8-bit counters: b is newer than a (1..127 ahead).
[[nodiscard]] constexpr bool seq_newer(std::uint8_t b, std::uint8_t a) {
  const auto d = static_cast<std::uint8_t>(b - a);
  return d >= 1 && d <= 127;
}
// Next 1..255 sequence value (0 is reserved for "none").
[[nodiscard]] constexpr std::uint8_t seq_next(std::uint8_t s) {
  return static_cast<std::uint8_t>(s == 255 ? 1 : s + 1);
}

}  // namespace ovicut::drivers::link
