// RobotLink against the RobotSimulator on the virtual CAN bus: every command,
// poses at standstill, paths, sterilise, stop, the robot's own faults
// (the link's failure cases are in robot_link_faults_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "algo/kinematics/opw.hpp"
#include "config/capacities.hpp"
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

TEST(RobotLinkSim, ConnectsReadyParkedInSafeZone) {
  Rig r;
  EXPECT_FALSE(r.link.status().valid);
  ASSERT_TRUE(r.connect());
  const auto& s = r.link.status();
  EXPECT_TRUE(s.in_safe_zone);
  EXPECT_TRUE(s.in_position);
  EXPECT_FALSE(s.moving);
  EXPECT_FALSE(s.fault);
  EXPECT_FALSE(r.link.heartbeat_lost());
  r.run_ms(1000);
  // Heartbeats both ways at 100 ms: ~10 each per second (status also on change).
  const auto hb = r.count_seen(Function::ControllerHeartbeat);
  EXPECT_GE(hb, 10u);
  EXPECT_LE(hb, 13u);
  EXPECT_GE(r.count_seen(Function::Status), 10u);
  EXPECT_TRUE(r.robot.controller_alive());
}

TEST(RobotLinkSim, GoScanPoseReportsTheFlangePoseAtStandstill) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.go_scan_pose(2));
  EXPECT_EQ(r.gate.last, RobotCommand::GoScanPose);
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().moving; }, 100));
  EXPECT_FALSE(r.link.status().in_safe_zone);
  EXPECT_FALSE(r.link.status().flange_valid);
  ASSERT_TRUE(r.run_until([&] { return standing_at(r.link.status(), 2); }, 5000));
  const Pose& want = r.rcfg.scan_poses[2];
  EXPECT_LT((r.link.status().flange.t - want.t).norm(), 0.002);  // 1 um wire resolution
  EXPECT_LT(rot_err(r.link.status().flange.R, want.R), 1e-6);
  EXPECT_FALSE(r.link.status().in_safe_zone);
  EXPECT_EQ(r.link.status().robot_last_seq, r.link.last_seq());
}

TEST(RobotLinkSim, ScanPoseOutOfRangeRefusedByTheRobot) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.go_scan_pose(17));
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.link.command_state(), CommandState::Refused);
  EXPECT_EQ(r.link.last_error(), LinkError::RobotRefused);
  EXPECT_EQ(r.link.last_ack_result(), link::AckResult::BadArgument);
}

TEST(RobotLinkSim, GoCalibPoseThenPark) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.go_calib_pose(1));
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().moving; }, 100));
  ASSERT_TRUE(r.run_until([&] { return standing_at(r.link.status(), 1); }, 5000));
  const Pose want = kin::forward(r.rcfg.model.opw, r.rcfg.calib_poses[1]);
  EXPECT_LT((r.link.status().flange.t - want.t).norm(), 0.002);
  EXPECT_FALSE(r.link.status().in_safe_zone);
  ASSERT_TRUE(r.link.park());
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().moving; }, 100));
  ASSERT_TRUE(r.run_until([&] { return r.link.status().in_safe_zone && r.link.status().in_position; }, 5000));
  EXPECT_LT((r.link.status().flange.t - kin::forward(r.rcfg.model.opw, r.rcfg.model.park).t).norm(), 0.002);
}

TEST(RobotLinkSim, PathMustBeAcknowledgedBeforeItRuns) {
  Rig r;
  ASSERT_TRUE(r.connect());
  EXPECT_FALSE(r.link.run_path(3));
  EXPECT_EQ(r.link.last_error(), LinkError::PathNotAcked);
  const auto path = test_path(r.rcfg, 20);
  ASSERT_TRUE(r.link.download_path(3, path));
  EXPECT_EQ(r.link.download_state(), DownloadState::Sending);
  EXPECT_FALSE(r.link.run_path(3));  // not yet acknowledged
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() != DownloadState::Sending; }, 1000));
  ASSERT_EQ(r.link.download_state(), DownloadState::Acked);
  EXPECT_EQ(r.count_seen(Function::PathData), 20u * 7u);
  EXPECT_TRUE(r.robot.path_loaded());
  EXPECT_FALSE(r.link.run_path(4));  // another path id
  EXPECT_EQ(r.link.last_error(), LinkError::PathNotAcked);
  ASSERT_TRUE(r.link.run_path(3));
  ASSERT_TRUE(r.accepted());
  // Progress rises through the path.
  ASSERT_TRUE(r.run_until([&] { return r.link.status().path_progress >= 10; }, 5000));
  EXPECT_TRUE(r.link.status().moving);
  EXPECT_FALSE(r.link.status().path_done);
  ASSERT_TRUE(r.run_until([&] { return r.link.status().path_done && standing_at(r.link.status(), 3); }, 5000));
  EXPECT_EQ(r.link.status().path_progress, 20);
  Pose last{path.back().q.toRotationMatrix(), path.back().p};
  const Pose flange = last * r.rcfg.tool.inverse();
  EXPECT_LT((r.link.status().flange.t - flange.t).norm(), 0.01);
  EXPECT_LT(rot_err(r.link.status().flange.R, flange.R), 1e-5);
}

TEST(RobotLinkSim, SteriliseDwellsAtThePark) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.go_scan_pose(0));
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().moving; }, 100));
  ASSERT_TRUE(r.run_until([&] { return standing_at(r.link.status(), 0); }, 5000));
  ASSERT_TRUE(r.link.sterilise(800));
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().moving; }, 100));
  ASSERT_TRUE(r.run_until([&] { return !r.link.status().moving && r.link.status().in_safe_zone; }, 5000));
  const hal::Nanos dwell_from = r.now();
  EXPECT_TRUE(r.link.status().busy);  // dwelling
  ASSERT_TRUE(r.run_until([&] { return !r.link.status().busy; }, 3000));
  const double dwell_ms = static_cast<double>(r.now() - dwell_from) * 1e-6;
  EXPECT_GE(dwell_ms, 780.0);
  EXPECT_LE(dwell_ms, 900.0);
  EXPECT_TRUE(r.link.status().in_safe_zone);
  EXPECT_TRUE(r.link.status().in_position);
}

TEST(RobotLinkSim, StopHaltsAMoveAndGoesOutEvenWhenTheGateSaysNo) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.go_scan_pose(2));
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().moving; }, 100));
  r.run_ms(50);
  r.gate.allow = false;
  const int asked = r.gate.asked;
  ASSERT_TRUE(r.link.stop());
  EXPECT_EQ(r.gate.asked, asked);  // Stop never asks
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return !r.link.status().moving; }, 50));
  EXPECT_FALSE(r.link.status().in_position);
  EXPECT_EQ(r.robot.last_command(), RobotCommand::Stop);
  const Joints q = r.robot.joints();
  r.run_ms(500);
  EXPECT_EQ(r.robot.joints(), q);  // it stays where it stopped
}

TEST(RobotLinkSim, StopPreemptsAPendingCommand) {
  Rig r;
  ASSERT_TRUE(r.connect());
  sim::CanFaults drop_cmd;
  drop_cmd.match_id = r.link.ids().id(Function::Command);
  drop_cmd.match_mask = 0x7FF;
  drop_cmd.drop_next = 1;
  r.bus.set_faults(0, drop_cmd);
  ASSERT_TRUE(r.link.go_scan_pose(1));  // lost on the wire
  EXPECT_EQ(r.link.command_state(), CommandState::Pending);
  EXPECT_FALSE(r.link.park());  // busy
  EXPECT_EQ(r.link.last_error(), LinkError::Busy);
  ASSERT_TRUE(r.link.stop());
  ASSERT_TRUE(r.accepted());
  EXPECT_EQ(r.link.pending_command(), RobotCommand::Stop);
  r.run_ms(1000);
  EXPECT_EQ(r.robot.last_command(), RobotCommand::Stop);
  EXPECT_TRUE(r.link.status().in_safe_zone);  // never moved
}

TEST(RobotLinkSim, FaultReportedThenResetFault) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.robot.inject_fault("fault_reported"));
  ASSERT_TRUE(r.run_until([&] { return r.link.status().fault; }, 200));
  EXPECT_EQ(r.link.status().fault_code, static_cast<int>(link::FaultCode::Reported));
  EXPECT_FALSE(r.link.status().ready);
  ASSERT_TRUE(r.link.go_scan_pose(0));
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.link.last_ack_result(), link::AckResult::Faulted);
  ASSERT_TRUE(r.link.reset_fault());
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return !r.link.status().fault && r.link.status().ready; }, 200));
  EXPECT_EQ(r.link.status().fault_code, 0);
  ASSERT_TRUE(r.link.go_scan_pose(0));
  EXPECT_TRUE(r.accepted());
}

TEST(RobotLinkSim, CommandRefusedFault) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.robot.inject_fault("command_refused"));
  EXPECT_FALSE(r.robot.inject_fault("no_such_fault"));
  ASSERT_TRUE(r.link.park());
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.link.last_error(), LinkError::RobotRefused);
  EXPECT_EQ(r.link.last_ack_result(), link::AckResult::Refused);
  EXPECT_EQ(r.robot.commands_executed(), 0u);
}

TEST(RobotLinkSim, StopMidPathFault) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.robot.inject_fault("stop_mid_path"));
  ASSERT_TRUE(r.link.download_path(1, test_path(r.rcfg, 20)));
  ASSERT_TRUE(r.run_until([&] { return r.link.download_state() == DownloadState::Acked; }, 1000));
  ASSERT_TRUE(r.link.run_path(1));
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().fault; }, 10000));
  const auto& s = r.link.status();
  EXPECT_EQ(s.fault_code, static_cast<int>(link::FaultCode::StoppedMidPath));
  EXPECT_FALSE(s.path_done);
  EXPECT_FALSE(s.moving);
  EXPECT_GE(s.path_progress, 10);
  EXPECT_LT(s.path_progress, 20);
}

TEST(RobotLinkSim, RequestPoseSendsAFreshPose) {
  Rig r;
  ASSERT_TRUE(r.connect());
  ASSERT_TRUE(r.link.request_pose());
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().flange_valid; }, 100));
  const auto seq = r.link.status().pose_seq;
  ASSERT_TRUE(r.link.request_pose());
  ASSERT_TRUE(r.accepted());
  ASSERT_TRUE(r.run_until([&] { return r.link.status().pose_seq != seq; }, 100));
  EXPECT_LT((r.link.status().flange.t - kin::forward(r.rcfg.model.opw, r.rcfg.model.park).t).norm(), 0.002);
}

// ---- heartbeat ------------------------------------------------------------------

}  // namespace
}  // namespace ovicut::test

namespace ovicut::test {
namespace {

TEST(RobotLinkSim, ReportedPoseNoiseIsApplied) {
  sim::RobotSimConfig rc = robot_config();
  rc.noise_mm = 0.5;
  rc.noise_deg = 0.1;
  Rig r(rc);
  ASSERT_TRUE(r.connect());
  double sum_sq = 0;
  const Pose truth = kin::forward(rc.model.opw, rc.model.park);
  for (int i = 0; i < 20; ++i) {
    const auto seq = r.link.status().pose_seq;
    ASSERT_TRUE(r.link.request_pose());
    ASSERT_TRUE(r.accepted());
    ASSERT_TRUE(r.run_until([&] { return r.link.status().flange_valid && r.link.status().pose_seq != seq; }, 100));
    sum_sq += (r.link.status().flange.t - truth.t).squaredNorm();
  }
  const double rms_per_axis = std::sqrt(sum_sq / 60.0);
  EXPECT_GT(rms_per_axis, 0.3);
  EXPECT_LT(rms_per_axis, 0.8);
  EXPECT_LT((r.robot.flange().t - truth.t).norm(), 1e-9);  // the robot itself did not move
}

TEST(RobotSimulator, FaultNamesAndCellConfig) {
  const auto names = sim::RobotSimulator::fault_names();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names[0], "heartbeat_stops");
  config::CellConfig c;
  c.scan.poses.push_back(config::ScanPose{1, 1, Pose{}});
  c.cut_link.node_id = 7;
  const auto scan = sim::RobotSimConfig::scanning(c);
  const auto cut = sim::RobotSimConfig::cutting(c);
  EXPECT_EQ(scan.scan_poses.size(), 1u);
  EXPECT_TRUE(cut.scan_poses.empty());
  EXPECT_EQ(cut.link.node_id, 7);
  // The robot holds what the cell downloads: approach, 400 waypoints, retract
  // (config/capacities.hpp), the same figure as the cell's link.
  EXPECT_EQ(cut.max_waypoints, 402u);
  EXPECT_EQ(cut.max_waypoints, config::robot_path_points(c.capacity));
}

}  // namespace
}  // namespace ovicut::test
