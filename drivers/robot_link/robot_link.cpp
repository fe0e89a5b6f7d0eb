#include "drivers/robot_link/robot_link.hpp"

#include <algorithm>

#include "drivers/robot_link/wire_pose.hpp"

namespace ovicut::drivers {

using namespace link;

const char* to_string(LinkError e) {
  switch (e) {
    case LinkError::None:
      return "none";
    case LinkError::RefusedByGate:
      return "refused by the interlocks";
    case LinkError::Busy:
      return "busy";
    case LinkError::NotConnected:
      return "robot heartbeat lost";
    case LinkError::BadArgument:
      return "bad argument";
    case LinkError::PathNotAcked:
      return "path not acknowledged";
    case LinkError::PathTooLong:
      return "path too long";
    case LinkError::AckTimeout:
      return "no acknowledgement";
    case LinkError::RobotRefused:
      return "refused by the robot";
    case LinkError::PathRejected:
      return "path refused by the robot";
    case LinkError::SendFailed:
      return "bus error";
  }
  return "?";
}

RobotLink::RobotLink(const config::RobotLinkConfig& cfg, hal::CanBus& bus, CommandGate& gate, std::size_t path_capacity,
                     std::uint8_t session)
    : cfg_(cfg), bus_(bus), gate_(gate), session_(session) {
  ids_.base = static_cast<std::uint32_t>(cfg.frame_base_id);
  ids_.node = static_cast<std::uint8_t>(cfg.node_id);
  if (path_capacity == 0) path_capacity = static_cast<std::size_t>(config::CapacityConfig{}.max_waypoints_per_cut);
  requested_capacity_ = path_capacity;
  // Never more than the wire can index; configure() refuses the request then.
  path_.resize(std::min(path_capacity, static_cast<std::size_t>(kMaxWaypointsOnWire)));
}

Expected<void, DriverError> RobotLink::configure() {
  if (configured_) return {};
  if (requested_capacity_ > static_cast<std::size_t>(kMaxWaypointsOnWire))
    return unexpected(DriverError::make(
        DriverErrorCode::Capacity, "capacity.max_waypoints_per_cut: %zu waypoints, the robot link carries at most %d",
        requested_capacity_, kMaxWaypointsOnWire));
  // Only this link's robot-to-controller frames.
  const hal::CanFilter filters[] = {{ids_.id(Function::Ack), 0x7FF, false},
                                    {ids_.id(Function::Status), 0x7FF, false},
                                    {ids_.id(Function::PathAck), 0x7FF, false},
                                    {ids_.id(Function::Pose), 0x7FF, false}};
  if (!bus_.set_filters(filters))
    return unexpected(DriverError::make(DriverErrorCode::Bus, "robot link node %d: the bus refused the receive filters",
                                        cfg_.node_id));
  configured_ = true;
  return {};
}

bool RobotLink::transmit(const hal::CanFrame& f) {
  switch (bus_.send(f)) {
    case hal::SendResult::Sent:
      ++counters_.tx_frames;
      return true;
    case hal::SendResult::NoRoom:
      ++counters_.tx_no_room;
      return false;
    case hal::SendResult::Error:
      ++counters_.tx_errors;
      return false;
  }
  return false;
}

// ---- commands -----------------------------------------------------------------

bool RobotLink::command(RobotCommand cmd, int arg) {
  const auto code = static_cast<int>(cmd);
  if (code < 1 || code > kMaxCommandCode || arg < 0) return fail(LinkError::BadArgument);
  if (cmd != RobotCommand::Stop) {
    if (cmd_state_ == CommandState::Pending) return fail(LinkError::Busy);
    if (hb_lost_ || !ever_status_) return fail(LinkError::NotConnected);
    if (cmd == RobotCommand::RunPath && (download_ != DownloadState::Acked || path_id_ != arg))
      return fail(LinkError::PathNotAcked);
    if (!gate_.permit(*this, cmd, arg)) return fail(LinkError::RefusedByGate);
  }
  cmd_ = Pending{cmd, arg, next_seq_, now_, 0, true};
  next_seq_ = seq_next(next_seq_);
  cmd_state_ = CommandState::Pending;
  error_ = LinkError::None;
  send_command_frame();
  return true;
}

bool RobotLink::send_command_frame() {
  if (session_ == 0) session_ = 1;  // a command before the first step
  const hal::CanFrame f = encode(ids_, CommandFrame{cmd_.seq, cmd_.cmd, session_, cmd_.arg});
  if (!transmit(f)) {
    cmd_.unsent = true;
    return false;
  }
  cmd_.unsent = false;
  cmd_.sent_at = now_;
  ++cmd_.attempts;
  return true;
}

void RobotLink::step_command() {
  if (cmd_state_ != CommandState::Pending) return;
  const bool due = cmd_.unsent || now_ - cmd_.sent_at >= hal::ms_to_ns(cfg_.ack_timeout_ms);
  if (!due) return;
  if (!cmd_.unsent && cmd_.attempts > cfg_.command_retries) {
    cmd_state_ = CommandState::TimedOut;
    error_ = LinkError::AckTimeout;
    return;
  }
  // The interlocks may have changed since the first frame: ask again.
  if (cmd_.cmd != RobotCommand::Stop && !gate_.permit(*this, cmd_.cmd, cmd_.arg)) {
    cmd_state_ = CommandState::Refused;
    error_ = LinkError::RefusedByGate;
    return;
  }
  if (!cmd_.unsent) ++counters_.retries;
  send_command_frame();
}

void RobotLink::on_ack(const AckFrame& m) {
  if (cmd_state_ != CommandState::Pending || m.seq != cmd_.seq || m.cmd != cmd_.cmd || m.session != session_ ||
      cmd_.attempts == 0) {
    ++counters_.rx_stale;
    return;
  }
  ++counters_.rx_accepted;
  ack_result_ = m.result;
  status_.last_acked_seq = m.seq;
  if (m.result == AckResult::Accepted) {
    cmd_state_ = CommandState::Accepted;
  } else {
    cmd_state_ = CommandState::Refused;
    error_ = LinkError::RobotRefused;
  }
}

// ---- status, pose -------------------------------------------------------------

void RobotLink::on_status(const StatusFrame& m) {
  const bool resync = !ever_status_ || hb_lost_;
  if (!resync && !seq_newer(m.counter, status_counter_)) {
    ++counters_.rx_stale;
    return;
  }
  ++counters_.rx_accepted;
  ever_status_ = true;
  status_counter_ = m.counter;
  last_status_ = now_;
  hb_lost_ = false;
  RobotStatus& s = status_;
  s.valid = true;
  s.ready = m.bits & status_bit::kReady;
  s.moving = m.bits & status_bit::kMoving;
  s.in_position = m.bits & status_bit::kInPosition;
  s.in_safe_zone = m.bits & status_bit::kInSafeZone;
  s.path_done = m.bits & status_bit::kPathDone;
  s.fault = m.bits & status_bit::kFault;
  s.path_loaded = m.bits & status_bit::kPathLoaded;
  s.busy = m.bits & status_bit::kBusy;
  s.fault_code = m.fault_code;
  s.target = m.target;
  s.path_progress = m.progress;
  s.robot_last_seq = m.last_seq;
  s.stamp = now_;
  if (s.moving) {
    s.flange_valid = false;  // the pose belongs to a standstill that is over
    pose_next_part_ = 0;
  }
}

void RobotLink::on_pose(const PoseFrame& m) {
  if (m.part == 0) {
    if (m.pose_seq == pose_done_seq_ || (pose_done_seq_ != 0 && !seq_newer(m.pose_seq, pose_done_seq_))) {
      ++counters_.rx_stale;  // a replay of a pose already taken
      return;
    }
    pose_seq_ = m.pose_seq;
    pose_next_part_ = 0;
  } else if (m.pose_seq != pose_seq_ || m.part != pose_next_part_) {
    // A duplicate of the part just taken is harmless; anything else out of
    // order spoils the message.
    if (!(m.pose_seq == pose_seq_ && m.part + 1 == pose_next_part_ && pose_parts_[m.part] == m.value))
      pose_next_part_ = 0xFF;
    ++counters_.rx_stale;
    return;
  }
  pose_parts_[m.part] = m.value;
  pose_next_part_ = static_cast<std::uint8_t>(m.part + 1);
  ++counters_.rx_accepted;
  if (pose_next_part_ < kPoseParts) return;
  WireWaypoint w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = pose_parts_[i];
  pose_next_part_ = 0;
  if (crc32_waypoints(&w, 1) != static_cast<std::uint32_t>(pose_parts_[7])) {
    ++counters_.rx_bad_crc;
    return;
  }
  pose_done_seq_ = m.pose_seq;
  if (status_.moving) return;
  status_.flange = from_wire(w);
  status_.flange_valid = true;
  status_.pose_seq = m.pose_seq;
  status_.flange_stamp = now_;
}

// ---- path download --------------------------------------------------------------

bool RobotLink::download_path(int j, std::span<const PathPoint> points) {
  if (download_ == DownloadState::Sending) return fail(LinkError::Busy);
  if (j < 0 || j > 255 || points.empty()) return fail(LinkError::BadArgument);
  if (points.size() > path_.size()) return fail(LinkError::PathTooLong);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto w = to_wire(points[i].p, points[i].q);
    if (!w) return fail(LinkError::BadArgument);
    path_[i] = *w;
  }
  path_n_ = points.size();
  path_id_ = j;
  transfer_ = seq_next(transfer_);
  path_crc_ = crc32_waypoints(path_.data(), path_n_);
  cursor_ = 0;
  end_attempts_ = 0;
  download_ = DownloadState::Sending;
  error_ = LinkError::None;
  return true;
}

void RobotLink::step_download() {
  if (download_ != DownloadState::Sending) return;
  const std::size_t data_frames = path_n_ * static_cast<std::size_t>(kElements);
  const std::size_t end_at = data_frames + 1;
  int budget = cfg_.path_frames_per_step > 0 ? cfg_.path_frames_per_step : 1;
  while (budget-- > 0 && cursor_ <= end_at) {
    hal::CanFrame f;
    if (cursor_ == 0) {
      f = encode(ids_, PathControlFrame{PathOp::Begin, transfer_, static_cast<std::uint8_t>(path_id_),
                                        static_cast<std::uint16_t>(path_n_), 0});
    } else if (cursor_ < end_at) {
      const std::size_t k = cursor_ - 1;
      const std::size_t wp = k / kElements, el = k % kElements;
      f = encode(
          ids_, PathDataFrame{static_cast<std::uint16_t>(wp), static_cast<std::uint8_t>(el), path_[wp][el], transfer_});
    } else {
      f = encode(ids_, PathControlFrame{PathOp::End, transfer_, static_cast<std::uint8_t>(path_id_), 0, path_crc_});
    }
    if (!transmit(f)) return;  // no room: the same frame next step
    if (cursor_ == end_at) {
      end_sent_at_ = now_;
      ++end_attempts_;
    }
    ++cursor_;
  }
  if (cursor_ > end_at && now_ - end_sent_at_ >= hal::ms_to_ns(cfg_.ack_timeout_ms)) {
    if (end_attempts_ > cfg_.command_retries) {
      download_ = DownloadState::Rejected;
      error_ = LinkError::AckTimeout;
      return;
    }
    ++counters_.retries;
    cursor_ = end_at;  // the robot answers a repeated End with the same ack
  }
}

void RobotLink::on_path_ack(const PathAckFrame& m) {
  if (download_ != DownloadState::Sending || m.transfer != transfer_ || m.path != path_id_ || end_attempts_ == 0) {
    ++counters_.rx_stale;
    return;
  }
  ++counters_.rx_accepted;
  path_result_ = m.result;
  if (m.result == PathResult::Accepted && m.crc == path_crc_) {
    download_ = DownloadState::Acked;
  } else {
    download_ = DownloadState::Rejected;
    error_ = LinkError::PathRejected;
  }
}

// ---- the cycle ------------------------------------------------------------------

void RobotLink::handle(const hal::CanFrame& f) {
  ++counters_.rx_frames;
  const auto fn = ids_.function_of(f);
  if (!fn) {
    ++counters_.rx_foreign;
    return;
  }
  auto tally = [this](DecodeResult r) {
    switch (r) {
      case DecodeResult::Ok:
        return true;
      case DecodeResult::NotOurs:
        ++counters_.rx_foreign;
        break;
      case DecodeResult::BadFormat:
        ++counters_.rx_bad_format;
        break;
      case DecodeResult::BadCrc:
        ++counters_.rx_bad_crc;
        break;
      case DecodeResult::BadField:
        ++counters_.rx_bad_field;
        break;
    }
    return false;
  };
  switch (*fn) {
    case Function::Status: {
      StatusFrame m;
      if (tally(decode(f, ids_, m))) on_status(m);
      break;
    }
    case Function::Ack: {
      AckFrame m;
      if (tally(decode(f, ids_, m))) on_ack(m);
      break;
    }
    case Function::Pose: {
      PoseFrame m;
      if (tally(decode(f, ids_, m))) on_pose(m);
      break;
    }
    case Function::PathAck: {
      PathAckFrame m;
      if (tally(decode(f, ids_, m))) on_path_ack(m);
      break;
    }
    default:
      ++counters_.rx_foreign;
      break;  // controller-to-robot frames (another controller?)
  }
}

void RobotLink::mark_lost() {
  if (!hb_lost_) ++counters_.heartbeat_losses;
  hb_lost_ = true;
  const RobotStatus keep = status_;
  status_ = RobotStatus{};
  status_.last_acked_seq = keep.last_acked_seq;
  status_.robot_last_seq = keep.robot_last_seq;
  status_.fault = keep.fault;
  status_.fault_code = keep.fault_code;
  status_.stamp = keep.stamp;
}

void RobotLink::step(hal::Nanos now) {
  // Unconfigured: silent. No heartbeat goes out, so the robot's own watchdog
  // holds it, and command() answers NotConnected.
  if (!configured_) return;
  if (!started_) {
    started_ = true;
    start_ = last_status_ = now;
    next_hb_ = now;
    if (session_ == 0) session_ = static_cast<std::uint8_t>(((now / 1000) % 255) + 1);
  }
  if (now > now_) now_ = now;
  hal::CanFrame f;
  for (int i = 0; i < cfg_.rx_frames_per_step && bus_.receive(f); ++i) {
    if (f.error || f.rtr || f.extended) {
      ++counters_.rx_frames;
      ++counters_.rx_foreign;
      continue;
    }
    handle(f);
  }
  if (now_ - last_status_ > hal::ms_to_ns(cfg_.heartbeat_timeout_ms)) mark_lost();
  if (now_ >= next_hb_) {
    const hal::CanFrame hb = encode(ids_, ControllerHeartbeatFrame{hb_counter_, session_, 1});
    if (transmit(hb)) {
      hb_counter_ = static_cast<std::uint8_t>(hb_counter_ + 1);
      next_hb_ += hal::ms_to_ns(cfg_.heartbeat_period_ms);
      if (next_hb_ <= now_) next_hb_ = now_ + hal::ms_to_ns(cfg_.heartbeat_period_ms);
    }
  }
  step_command();
  step_download();
}

}  // namespace ovicut::drivers
