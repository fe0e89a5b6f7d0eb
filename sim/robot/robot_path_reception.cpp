// RobotSimulator's path reception: the path download over the link
// (PathControl begin / end with the waypoints' CRC, PathData elements),
// acknowledged as the real controller does. The other frames and commands
// are in robot_simulator.cpp, the motion in robot_motion.cpp.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "sim/robot/robot_simulator.hpp"

namespace ovicut::sim {

using namespace drivers::link;

void RobotSimulator::on_path_control(const PathControlFrame& m) {
  switch (m.op) {
    case PathOp::Begin: {
      PathAckFrame a{m.transfer, m.path, PathResult::Accepted, 0};
      if (rx_active_ && m.transfer == rx_transfer_) return;  // a duplicate Begin
      if (phase_ == Phase::PathRun || phase_ == Phase::PathApproach)
        a.result = PathResult::Busy;
      else if (m.count > path_.size())
        a.result = PathResult::Capacity;
      if (a.result != PathResult::Accepted) {
        send(encode(ids_, a));
        return;
      }
      path_loaded_ = false;  // the old path is being overwritten
      rx_active_ = true;
      rx_broken_ = false;
      rx_acked_ = false;
      rx_transfer_ = m.transfer;
      rx_path_ = m.path;
      rx_count_ = m.count;
      rx_next_ = 0;
      return;
    }
    case PathOp::End: {
      if (rx_acked_ && m.transfer == rx_last_ack_.transfer && m.path == rx_last_ack_.path) {
        send(encode(ids_, rx_last_ack_));  // a repeated End: the same answer
        return;
      }
      if (!rx_active_ || m.transfer != rx_transfer_ || m.path != rx_path_) {
        send(encode(ids_, PathAckFrame{m.transfer, m.path, PathResult::NoBegin, 0}));
        return;
      }
      const std::size_t want = static_cast<std::size_t>(rx_count_) * kElements;
      const std::uint32_t crc = crc32_waypoints(path_.data(), std::min<std::size_t>(rx_next_ / kElements, rx_count_));
      PathAckFrame a{m.transfer, m.path, PathResult::Accepted, crc};
      if (rx_broken_)
        a.result = PathResult::Sequence;
      else if (rx_next_ != want)
        a.result = PathResult::CountMismatch;
      else if (crc != m.crc)
        a.result = PathResult::CrcMismatch;
      if (a.result == PathResult::Accepted) {
        path_loaded_ = true;
        path_id_ = m.path;
        path_n_ = rx_count_;
      }
      rx_active_ = false;
      rx_acked_ = true;
      rx_last_ack_ = a;
      send(encode(ids_, a));
      return;
    }
    case PathOp::Abort:
      rx_active_ = false;
      return;
  }
}

void RobotSimulator::on_path_data(const PathDataFrame& m) {
  if (!rx_active_ || m.transfer != rx_transfer_) {
    ++rejected_;
    return;
  }
  const std::size_t k = static_cast<std::size_t>(m.waypoint) * kElements + m.element;
  const std::size_t want = static_cast<std::size_t>(rx_count_) * kElements;
  if (k == rx_next_ && k < want) {
    path_[m.waypoint][m.element] = m.value;
    ++rx_next_;
    return;
  }
  if (k + 1 == rx_next_ && path_[m.waypoint][m.element] == m.value) {
    ++duplicates_;  // the same frame twice: harmless
    return;
  }
  ++rejected_;
  rx_broken_ = true;  // a gap or a frame out of order: the whole download is refused
}

}  // namespace ovicut::sim
