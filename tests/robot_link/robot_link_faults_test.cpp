// RobotLink against the RobotSimulator on the virtual CAN bus, when things
// go wrong: heartbeat loss both ways, a babbling node, corrupted / duplicated /
// reordered frames, lost acks, faulty path downloads, the interlock gate.
#include <gtest/gtest.h>

#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "drivers/robot_link/protocol.hpp"
#include "rig.hpp"

namespace ovicut::test {
namespace {

using drivers::CommandState;
using drivers::DownloadState;
using drivers::LinkError;
using drivers::RobotCommand;
namespace link = drivers::link;
using link::Function;

TEST(RobotLinkSim, HeartbeatLossDetectedWithinTimeout) {
  Rig r;
  ASSERT_TRUE(r.connect());
  r.run_ms(237);  // somewhere between two heartbeats
  ASSERT_TRUE(r.robot.inject_fault("heartbeat_stops"));
  const hal::Nanos t0 = r.now();
  ASSERT_TRUE(r.run_until([&] { return r.link.heartbeat_lost(); }, 2000));
  const double after_ms = static_cast<double>(r.now() - t0) * 1e-6;
  EXPECT_LE(after_ms, 501.0);  // timeout 500 ms, counted from the last frame heard
  EXPECT_GE(after_ms, 390.0);  // not before: the last frame came <= one period before t0
  const auto& s = r.link.status();
  EXPECT_FALSE(s.valid);
  EXPECT_FALSE(s.ready);
  EXPECT_FALSE(s.in_safe_zone);  // unknown is never safe
  EXPECT_FALSE(s.flange_valid);
  EXPECT_EQ(r.link.counters().heartbeat_losses, 1u);
  EXPECT_FALSE(r.link.park());
  EXPECT_EQ(r.link.last_error(), LinkError::NotConnected);
  ASSERT_TRUE(r.link.stop());  // Stop still goes out, and the robot still obeys
  r.run_ms(10);
  EXPECT_EQ(r.robot.last_command(), RobotCommand::Stop);
  // The robot comes back: the link hears it again, the loss stays counted.
  r.robot.clear_faults();
  ASSERT_TRUE(r.run_until([&] { return !r.link.heartbeat_lost() && r.link.status().valid; }, 300));
  EXPECT_EQ(r.link.counters().heartbeat_losses, 1u);
}

TEST(RobotLinkSim, NoRobotAtAllIsLostAfterTheTimeout) {
  Rig r;
  r.bus.set_bus_off(1, true);
  r.run_ms(499);
  EXPECT_FALSE(r.link.heartbeat_lost());
  EXPECT_FALSE(r.link.status().valid);
  EXPECT_FALSE(r.link.go_scan_pose(0));
  EXPECT_EQ(r.link.last_error(), LinkError::NotConnected);
  r.run_ms(3);
  EXPECT_TRUE(r.link.heartbeat_lost());
}

TEST(RobotLinkSim, RobotWatchdogStopsWhenTheControllerFallsSilent) {
  Rig r(robot_config(0.1));  // a slow move: still moving when the watchdog trips
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.go_scan_pose(2));
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.robot.moving(); }, 100));
  r.link_running = false;  // ovicut hangs
  const hal::Nanos t0 = r.now();
  ASSERT_TRUE(r.run_until([&] { return !r.robot.moving(); }, 2000));
  EXPECT_LE(static_cast<double>(r.now() - t0) * 1e-6, 501.0);
  EXPECT_EQ(r.robot.fault_code(), static_cast<int>(link::FaultCode::ControllerHeartbeatLost));
  EXPECT_FALSE(r.robot.controller_alive());
}

TEST(RobotLinkSim, BabblingNodeStarvesTheLinkAndTheLossIsDetected) {
  Rig r;
  ASSERT_TRUE(r.connect());
  // A node jabbering on the robot status id (garbage: bad CRC), faster than the link reads.
  r.bus.set_babbling(2, r.link.ids().id(Function::Status), 2000);
  ASSERT_TRUE(r.run_until([&] { return r.link.heartbeat_lost(); }, 1000));
  EXPECT_GT(r.bus.endpoint(0).counters().rx_overruns, 0u);
  EXPECT_GT(r.link.counters().rx_bad_crc, 0u);
  r.bus.set_babbling(2, 0, 0);
  ASSERT_TRUE(r.run_until([&] { return !r.link.heartbeat_lost(); }, 1000));
}

// ---- corrupted, duplicated, reordered frames ---------------------------------------------

TEST(RobotLinkSim, CorruptedFramesAreRejectedBothWays) {
  Rig r;
  ASSERT_TRUE(r.connect());
  // Robot -> controller: 15 % of its frames corrupted.
  sim::CanFaults f;
  f.corrupt_p = 0.15;
  r.bus.set_faults(1, f);
  ASSERT_TRUE(r.link.go_scan_pose(1));
  r.run_until([&] { return r.link.command_state() != CommandState::Pending; }, 3000);
  ASSERT_EQ(r.link.command_state(), CommandState::Accepted);
  ASSERT_TRUE(r.run_until(
      [&] {
        const auto& s = r.link.status();
        return s.valid && !s.moving && s.in_position && s.target == 1;
      },
      8000));
  // A pose is 8 frames: ask again until one arrives whole (retries ride out lost acks).
  for (int i = 0; i < 30 && !r.link.status().flange_valid; ++i) {
    if (r.link.command_state() != CommandState::Pending) (void)r.link.request_pose();
    r.run_ms(50);
  }
  ASSERT_TRUE(r.link.status().flange_valid);
  EXPECT_GT(r.link.counters().rx_bad_crc, 0u);
  // Whatever got through is exact: no corrupted pose was taken.
  EXPECT_LT((r.link.status().flange.t - r.rcfg.scan_poses[1].t).norm(), 0.002);
  r.bus.clear_faults(1);
  // Controller -> robot: the command frame corrupted once; the retry gets through.
  sim::CanFaults c;
  c.match_id = r.link.ids().id(Function::Command);
  c.match_mask = 0x7FF;
  c.corrupt_next = 1;
  r.bus.set_faults(0, c);
  const auto executed = r.robot.commands_executed();
  const auto rejected = r.robot.frames_rejected();
  ASSERT_TRUE(r.link.park());
  ASSERT_TRUE(r.accepted());
  EXPECT_EQ(r.robot.frames_rejected(), rejected + 1);
  EXPECT_EQ(r.robot.commands_executed(), executed + 1);
  EXPECT_EQ(r.link.counters().retries, 1u);
}

TEST(RobotLinkSim, DuplicatedCommandExecutesOnce) {
  Rig r;
  ASSERT_TRUE(r.connect());
  sim::CanFaults d;
  d.duplicate_p = 1.0;  // every controller frame twice
  r.bus.set_faults(0, d);
  ASSERT_TRUE(r.link.go_scan_pose(0));
  ASSERT_TRUE(r.accepted());
  r.run_ms(200);
  EXPECT_EQ(r.robot.commands_executed(), 1u);
  EXPECT_GE(r.robot.duplicates_seen(), 1u);
  // Duplicated robot frames: stale status counters are dropped by the link.
  r.bus.clear_faults(0);
  r.bus.set_faults(1, d);
  const auto stale = r.link.counters().rx_stale;
  r.run_ms(500);
  EXPECT_GE(r.link.counters().rx_stale, stale + 4);
  ASSERT_TRUE(r.run_until([&] { return standing_at(r.link.status(), 0); }, 5000));
}

TEST(RobotLinkSim, ReorderedAndReplayedFramesAreRejected) {
  Rig r;
  ASSERT_TRUE(r.connect());
  // A status frame held back so that newer ones overtake it.
  sim::CanFaults o;
  o.match_id = r.link.ids().id(Function::Status);
  o.match_mask = 0x7FF;
  o.reorder_next = 1;
  o.reorder_hold = hal::ms_to_ns(250);
  r.bus.set_faults(1, o);
  const auto stale = r.link.counters().rx_stale;
  r.run_ms(600);
  EXPECT_EQ(r.bus.stats().reordered, 1u);
  EXPECT_EQ(r.link.counters().rx_stale, stale + 1);
  // Replay attack by the spy: a captured old command arrives again after a
  // newer one; the robot neither re-executes the old one nor takes it as new.
  ASSERT_TRUE(r.link.go_scan_pose(1));
  ASSERT_TRUE(r.accepted());
  hal::CanFrame old_cmd{};
  for (const auto& f : r.seen)
    if (f.id == r.link.ids().id(Function::Command)) old_cmd = f;
  ASSERT_EQ(old_cmd.dlc, 8);
  ASSERT_TRUE(r.run_until([&] { return standing_at(r.link.status(), 1); }, 5000));
  ASSERT_TRUE(r.link.park());
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().in_safe_zone && !r.link.status().busy; }, 5000));
  const auto executed = r.robot.commands_executed();
  const auto rejected = r.robot.frames_rejected();
  ASSERT_EQ(r.spy.send(old_cmd), hal::SendResult::Sent);
  r.run_ms(300);
  EXPECT_EQ(r.robot.commands_executed(), executed);
  EXPECT_EQ(r.robot.frames_rejected(), rejected + 1);
  EXPECT_TRUE(r.link.status().in_safe_zone);  // it did not go back to scan pose 1
  // A replayed status frame is stale too.
  hal::CanFrame old_status{};
  for (const auto& f : r.seen)
    if (f.id == r.link.ids().id(Function::Status)) {
      old_status = f;
      break;
    }
  const auto stale2 = r.link.counters().rx_stale;
  ASSERT_EQ(r.spy.send(old_status), hal::SendResult::Sent);
  r.run_ms(2);
  EXPECT_EQ(r.link.counters().rx_stale, stale2 + 1);
}

TEST(RobotLinkSim, LostAckRetriedThenTimesOut) {
  Rig r;
  ASSERT_TRUE(r.connect());
  sim::CanFaults a;
  a.match_id = r.link.ids().id(Function::Ack);
  a.match_mask = 0x7FF;
  a.drop_p = 1.0;
  r.bus.set_faults(1, a);
  ASSERT_TRUE(r.link.go_scan_pose(0));
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.link.command_state(), CommandState::TimedOut);
  EXPECT_EQ(r.link.last_error(), LinkError::AckTimeout);
  EXPECT_EQ(r.link.counters().retries, 2u);
  EXPECT_EQ(r.robot.commands_executed(), 1u);  // retries are duplicates: executed once
  EXPECT_EQ(r.robot.duplicates_seen(), 2u);
}

// ---- path downloads ----------------------------------------------------------------------------

TEST(RobotLinkSim, PathDownloadWithACorruptedSegmentIsRefused) {
  Rig r;
  ASSERT_TRUE(r.connect());
  sim::CanFaults c;
  c.match_id = r.link.ids().id(Function::PathData);
  c.match_mask = 0x7FF;
  c.corrupt_next = 1;
  r.bus.set_faults(0, c);
  const auto path = test_path(r.rcfg, 30);
  ASSERT_TRUE(r.link.download_path(2, path));
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() != DownloadState::Sending; }, 1000));
  EXPECT_EQ(r.link.download_state(), DownloadState::Rejected);
  EXPECT_EQ(r.link.last_error(), LinkError::PathRejected);
  EXPECT_EQ(r.link.path_result(), link::PathResult::Sequence);
  EXPECT_FALSE(r.robot.path_loaded());
  EXPECT_FALSE(r.link.run_path(2));
  EXPECT_EQ(r.link.last_error(), LinkError::PathNotAcked);
  // A clean second try is taken.
  ASSERT_TRUE(r.link.download_path(2, path));
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() != DownloadState::Sending; }, 1000));
  EXPECT_EQ(r.link.download_state(), DownloadState::Acked);
  EXPECT_TRUE(r.robot.path_loaded());
}

TEST(RobotLinkSim, PathDownloadWithALostOrDuplicatedFrame) {
  Rig r;
  ASSERT_TRUE(r.connect());
  const auto path = test_path(r.rcfg, 10);
  sim::CanFaults f;
  f.match_id = r.link.ids().id(Function::PathData);
  f.match_mask = 0x7FF;
  f.drop_next = 1;
  r.bus.set_faults(0, f);
  ASSERT_TRUE(r.link.download_path(1, path));
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() != DownloadState::Sending; }, 1000));
  EXPECT_EQ(r.link.download_state(), DownloadState::Rejected);
  // Duplicated frames are harmless: each is the frame just taken.
  f.drop_next = 0;
  f.duplicate_p = 1.0;
  r.bus.set_faults(0, f);
  ASSERT_TRUE(r.link.download_path(1, path));
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() != DownloadState::Sending; }, 1000));
  EXPECT_EQ(r.link.download_state(), DownloadState::Acked);
  // Reordered: two data frames swapped.
  f.duplicate_p = 0;
  f.reorder_next = 1;
  f.reorder_hold = hal::ms_to_ns(1);
  r.bus.set_faults(0, f);
  ASSERT_TRUE(r.link.download_path(1, path));
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() != DownloadState::Sending; }, 1000));
  EXPECT_EQ(r.link.download_state(), DownloadState::Rejected);
  EXPECT_EQ(r.link.path_result(), link::PathResult::Sequence);
}

TEST(RobotLinkSim, PathWithAWrongChecksumIsRefusedByTheRobot) {
  // A forger with a valid CRC-8 on every frame but a path that does not match
  // its CRC-32: the robot answers CrcMismatch.
  Rig r;
  ASSERT_TRUE(r.connect());
  const link::LinkIds ids = r.link.ids();
  auto send = [&](const hal::CanFrame& f) { ASSERT_EQ(r.spy.send(f), hal::SendResult::Sent); };
  send(link::encode(ids, link::PathControlFrame{link::PathOp::Begin, 77, 9, 1, 0}));
  const link::WireWaypoint w{1000, 2000, 3000, 1000000000, 0, 0, 0};
  for (std::uint8_t e = 0; e < 7; ++e) send(link::encode(ids, link::PathDataFrame{0, e, w[e], 77}));
  send(link::encode(ids, link::PathControlFrame{link::PathOp::End, 77, 9, 0, link::crc32_waypoints(&w, 1) ^ 1u}));
  r.run_ms(5);
  link::PathAckFrame ack{};
  bool got = false;
  for (const auto& f : r.seen)
    if (link::decode(f, ids, ack) == link::DecodeResult::Ok) got = true;
  ASSERT_TRUE(got);
  EXPECT_EQ(ack.result, link::PathResult::CrcMismatch);
  EXPECT_EQ(ack.crc, link::crc32_waypoints(&w, 1));
  EXPECT_FALSE(r.robot.path_loaded());
}

TEST(RobotLinkSim, PathTooLongIsRefusedLocally) {
  Rig r;
  ASSERT_TRUE(r.connect());
  const auto path = test_path(r.rcfg, 401);
  EXPECT_FALSE(r.link.download_path(1, path));
  EXPECT_EQ(r.link.last_error(), LinkError::PathTooLong);
  EXPECT_EQ(r.link.download_state(), DownloadState::Idle);
}

// ---- the gate -------------------------------------------------------------------------------------

TEST(RobotLinkSim, GateRefusalKeepsTheCommandOffTheBus) {
  Rig r;
  ASSERT_TRUE(r.connect());
  r.gate.allow = false;
  const auto before = r.count_seen(Function::Command);
  for (RobotCommand c : {RobotCommand::GoScanPose, RobotCommand::GoCalibPose, RobotCommand::Park,
                         RobotCommand::Sterilise, RobotCommand::ResetFault, RobotCommand::RequestPose}) {
    EXPECT_FALSE(r.link.command(c, 0)) << link::to_string(c);
    EXPECT_EQ(r.link.last_error(), LinkError::RefusedByGate);
    EXPECT_EQ(r.gate.last, c);
  }
  r.run_ms(300);
  EXPECT_EQ(r.count_seen(Function::Command), before);
  EXPECT_EQ(r.robot.commands_executed(), 0u);
  EXPECT_TRUE(r.link.status().in_safe_zone);
}

TEST(RobotLinkSim, GateIsAskedAgainBeforeARetry) {
  Rig r;
  ASSERT_TRUE(r.connect());
  sim::CanFaults d;
  d.match_id = r.link.ids().id(Function::Command);
  d.match_mask = 0x7FF;
  d.drop_next = 1;
  r.bus.set_faults(0, d);
  ASSERT_TRUE(r.link.go_scan_pose(0));  // first frame lost
  r.run_ms(5);
  r.gate.allow = false;  // e.g. the guard opened meanwhile
  const auto sent = r.count_seen(Function::Command);
  r.run_ms(400);
  EXPECT_EQ(r.link.command_state(), CommandState::Refused);
  EXPECT_EQ(r.link.last_error(), LinkError::RefusedByGate);
  EXPECT_EQ(r.count_seen(Function::Command), sent);  // the retry never went out
  EXPECT_EQ(r.robot.commands_executed(), 0u);
}

}  // namespace
}  // namespace ovicut::test
