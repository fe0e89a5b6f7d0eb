#include "drivers/robot_link/protocol.hpp"

#include "drivers/robot_link/crc.hpp"

namespace ovicut::drivers::link {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

std::uint8_t frame_crc(std::uint32_t id, const Bytes& d) {
  const std::array<std::uint8_t, 9> buf{
      static_cast<std::uint8_t>(id >> 8), static_cast<std::uint8_t>(id), d[0], d[1], d[2], d[3], d[4], d[5], d[6]};
  return crc8(buf.data(), buf.size());
}

void put16(Bytes& d, int at, std::uint16_t v) {
  d[static_cast<std::size_t>(at)] = static_cast<std::uint8_t>(v);
  d[static_cast<std::size_t>(at + 1)] = static_cast<std::uint8_t>(v >> 8);
}
void put32(Bytes& d, int at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) d[static_cast<std::size_t>(at + i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t get16(const Bytes& d, int at) {
  return static_cast<std::uint16_t>(d[static_cast<std::size_t>(at)] | (d[static_cast<std::size_t>(at + 1)] << 8));
}
std::uint32_t get32(const Bytes& d, int at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(d[static_cast<std::size_t>(at + i)]) << (8 * i);
  return v;
}
bool zero(const Bytes& d, int from, int to) {
  for (int i = from; i <= to; ++i)
    if (d[static_cast<std::size_t>(i)] != 0) return false;
  return true;
}

hal::CanFrame make(const LinkIds& ids, Function fn, Bytes d) {
  hal::CanFrame f;
  f.id = ids.id(fn);
  f.dlc = 8;
  d[7] = frame_crc(f.id, d);
  f.data = d;
  return f;
}

// The checks common to every frame: ours, well-formed, CRC.
DecodeResult check(const hal::CanFrame& f, const LinkIds& ids, Function fn) {
  if (f.error || f.extended || f.id != ids.id(fn)) return DecodeResult::NotOurs;
  if (f.rtr || f.dlc != 8) return DecodeResult::BadFormat;
  if (frame_crc(f.id, f.data) != f.data[7]) return DecodeResult::BadCrc;
  return DecodeResult::Ok;
}

bool quat_element(std::uint8_t e) { return e >= 3; }

}  // namespace

std::optional<Function> LinkIds::function_of(const hal::CanFrame& f) const {
  if (f.error || f.extended || f.id < base || f.id > base + 0x7Fu) return std::nullopt;
  if ((f.id - base) % 16u != node) return std::nullopt;
  return static_cast<Function>((f.id - base) / 16u);
}

const char* to_string(RobotCommand c) {
  switch (c) {
    case RobotCommand::None:
      return "None";
    case RobotCommand::GoScanPose:
      return "GoScanPose";
    case RobotCommand::GoCalibPose:
      return "GoCalibPose";
    case RobotCommand::RunPath:
      return "RunPath";
    case RobotCommand::Park:
      return "Park";
    case RobotCommand::Sterilise:
      return "Sterilise";
    case RobotCommand::Stop:
      return "Stop";
    case RobotCommand::ResetFault:
      return "ResetFault";
    case RobotCommand::RequestPose:
      return "RequestPose";
    case RobotCommand::Retract:
      return "Retract";
  }
  return "?";
}

// ---- encoders ---------------------------------------------------------------

hal::CanFrame encode(const LinkIds& ids, const CommandFrame& m) {
  Bytes d{};
  d[0] = m.seq;
  d[1] = static_cast<std::uint8_t>(m.cmd);
  d[2] = m.session;
  put32(d, 3, static_cast<std::uint32_t>(m.arg));
  return make(ids, Function::Command, d);
}
hal::CanFrame encode(const LinkIds& ids, const AckFrame& m) {
  Bytes d{};
  d[0] = m.seq;
  d[1] = static_cast<std::uint8_t>(m.cmd);
  d[2] = static_cast<std::uint8_t>(m.result);
  d[3] = m.session;
  return make(ids, Function::Ack, d);
}
hal::CanFrame encode(const LinkIds& ids, const StatusFrame& m) {
  Bytes d{};
  d[0] = m.counter;
  d[1] = m.bits;
  d[2] = m.fault_code;
  d[3] = m.last_seq;
  d[4] = m.target;
  put16(d, 5, m.progress);
  return make(ids, Function::Status, d);
}
hal::CanFrame encode(const LinkIds& ids, const ControllerHeartbeatFrame& m) {
  Bytes d{};
  d[0] = m.counter;
  d[1] = m.session;
  d[2] = m.flags;
  return make(ids, Function::ControllerHeartbeat, d);
}
hal::CanFrame encode(const LinkIds& ids, const PathControlFrame& m) {
  Bytes d{};
  d[0] = static_cast<std::uint8_t>(m.op);
  d[1] = m.transfer;
  d[2] = m.path;
  if (m.op == PathOp::Begin) put16(d, 3, m.count);
  if (m.op == PathOp::End) put32(d, 3, m.crc);
  return make(ids, Function::PathControl, d);
}
hal::CanFrame encode(const LinkIds& ids, const PathAckFrame& m) {
  Bytes d{};
  d[0] = m.transfer;
  d[1] = m.path;
  d[2] = static_cast<std::uint8_t>(m.result);
  put32(d, 3, m.crc);
  return make(ids, Function::PathAck, d);
}
hal::CanFrame encode(const LinkIds& ids, const PathDataFrame& m) {
  Bytes d{};
  put16(d, 0, static_cast<std::uint16_t>((m.waypoint << 3) | (m.element & 7u)));
  put32(d, 2, static_cast<std::uint32_t>(m.value));
  d[6] = m.transfer;
  return make(ids, Function::PathData, d);
}
hal::CanFrame encode(const LinkIds& ids, const PoseFrame& m) {
  Bytes d{};
  d[0] = m.pose_seq;
  d[1] = m.part;
  put32(d, 2, static_cast<std::uint32_t>(m.value));
  return make(ids, Function::Pose, d);
}

// ---- decoders ---------------------------------------------------------------

DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, CommandFrame& out) {
  if (auto r = check(f, ids, Function::Command); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  if (d[0] == 0 || d[1] == 0 || d[1] > kMaxCommandCode || d[2] == 0) return DecodeResult::BadField;
  const auto arg = static_cast<std::int32_t>(get32(d, 3));
  if (arg < 0) return DecodeResult::BadField;
  out = CommandFrame{d[0], static_cast<RobotCommand>(d[1]), d[2], arg};
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, AckFrame& out) {
  if (auto r = check(f, ids, Function::Ack); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  if (d[0] == 0 || d[1] == 0 || d[1] > kMaxCommandCode || d[2] > kMaxAckResult || d[3] == 0 || !zero(d, 4, 6))
    return DecodeResult::BadField;
  out = AckFrame{d[0], static_cast<RobotCommand>(d[1]), static_cast<AckResult>(d[2]), d[3]};
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, StatusFrame& out) {
  if (auto r = check(f, ids, Function::Status); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  const bool fault = (d[1] & status_bit::kFault) != 0;
  if (fault != (d[2] != 0)) return DecodeResult::BadField;
  // Moving and in position exclude each other.
  if ((d[1] & status_bit::kMoving) && (d[1] & status_bit::kInPosition)) return DecodeResult::BadField;
  out = StatusFrame{d[0], d[1], d[2], d[3], d[4], get16(d, 5)};
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, ControllerHeartbeatFrame& out) {
  if (auto r = check(f, ids, Function::ControllerHeartbeat); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  if (d[1] == 0 || d[2] > 1 || !zero(d, 3, 6)) return DecodeResult::BadField;
  out = ControllerHeartbeatFrame{d[0], d[1], d[2]};
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PathControlFrame& out) {
  if (auto r = check(f, ids, Function::PathControl); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  PathControlFrame m;
  m.transfer = d[1];
  m.path = d[2];
  if (m.transfer == 0) return DecodeResult::BadField;
  switch (d[0]) {
    case 1:
      m.op = PathOp::Begin;
      m.count = get16(d, 3);
      if (m.count == 0 || m.count > kMaxWaypointsOnWire || !zero(d, 5, 6)) return DecodeResult::BadField;
      break;
    case 2:
      m.op = PathOp::End;
      m.crc = get32(d, 3);
      break;
    case 3:
      m.op = PathOp::Abort;
      if (!zero(d, 3, 6)) return DecodeResult::BadField;
      break;
    default:
      return DecodeResult::BadField;
  }
  out = m;
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PathAckFrame& out) {
  if (auto r = check(f, ids, Function::PathAck); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  if (d[0] == 0 || d[2] > kMaxPathResult) return DecodeResult::BadField;
  out = PathAckFrame{d[0], d[1], static_cast<PathResult>(d[2]), get32(d, 3)};
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PathDataFrame& out) {
  if (auto r = check(f, ids, Function::PathData); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  const std::uint16_t w = get16(d, 0);
  PathDataFrame m;
  m.waypoint = static_cast<std::uint16_t>(w >> 3);
  m.element = static_cast<std::uint8_t>(w & 7u);
  m.value = static_cast<std::int32_t>(get32(d, 2));
  m.transfer = d[6];
  if (m.element >= kElements || m.waypoint >= kMaxWaypointsOnWire || m.transfer == 0) return DecodeResult::BadField;
  if (quat_element(m.element) && (m.value > kQuatMax || m.value < -kQuatMax)) return DecodeResult::BadField;
  out = m;
  return DecodeResult::Ok;
}
DecodeResult decode(const hal::CanFrame& f, const LinkIds& ids, PoseFrame& out) {
  if (auto r = check(f, ids, Function::Pose); r != DecodeResult::Ok) return r;
  const Bytes& d = f.data;
  PoseFrame m{d[0], d[1], static_cast<std::int32_t>(get32(d, 2))};
  if (m.pose_seq == 0 || m.part >= kPoseParts || d[6] != 0) return DecodeResult::BadField;
  if (quat_element(m.part) && m.part < kElements && (m.value > kQuatMax || m.value < -kQuatMax))
    return DecodeResult::BadField;
  out = m;
  return DecodeResult::Ok;
}

std::uint32_t crc32_waypoints(const WireWaypoint* w, std::size_t n) {
  std::uint32_t c = crc32_init();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::int32_t v : w[i]) {
      const auto u = static_cast<std::uint32_t>(v);
      const std::array<std::uint8_t, 4> b{static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(u >> 8),
                                          static_cast<std::uint8_t>(u >> 16), static_cast<std::uint8_t>(u >> 24)};
      c = crc32_update(c, b.data(), 4);
    }
  }
  return crc32_final(c);
}

}  // namespace ovicut::drivers::link
