#include "scenario.hpp"

#include <cmath>
#include <vector>

#include "algo/kinematics/opw.hpp"
#include "link_fixture.hpp"

namespace ovicut::test {
namespace {

double rot_err(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

}  // namespace

ScenarioResult run_link_scenario(drivers::RobotLink& link, const sim::RobotSimConfig& robot,
                                 const std::function<hal::Nanos()>& tick) {
  using drivers::CommandState;
  const auto& s = link.status();
  std::string failed;
  auto wait = [&](const char* what, const std::function<bool()>& pred, double seconds) {
    if (!failed.empty()) return false;
    const hal::Nanos t0 = tick();
    for (hal::Nanos t = t0; t - t0 < static_cast<hal::Nanos>(seconds * 1e9); t = tick())
      if (pred()) return true;
    failed = std::string("timed out: ") + what;
    return false;
  };
  auto accepted = [&](const char* what, bool sent) {
    if (!failed.empty()) return false;
    if (!sent) {
      failed = std::string("refused at once: ") + what + " (" + drivers::to_string(link.last_error()) + ")";
      return false;
    }
    if (!wait(
            what, [&] { return link.command_state() != CommandState::Pending; }, 2.0))
      return false;
    if (link.command_state() != CommandState::Accepted) {
      failed = std::string("not accepted: ") + what + " (" + drivers::to_string(link.last_error()) + ")";
      return false;
    }
    return true;
  };
  auto check_pose = [&](const char* what, const Pose& want) {
    if (!failed.empty()) return;
    if ((s.flange.t - want.t).norm() > 0.01 || rot_err(s.flange.R, want.R) > 1e-5)
      failed = std::string("flange pose wrong after ") + what;
  };
  auto standing_at = [&](int target) {
    return [&, target] { return s.valid && !s.moving && s.in_position && s.target == target && s.flange_valid; };
  };

  wait(
      "robot ready", [&] { return s.valid && s.ready && s.in_safe_zone; }, 5.0);

  accepted("GoScanPose 1", link.go_scan_pose(1));
  wait("in position at scan pose 1", standing_at(1), 10.0);
  check_pose("GoScanPose 1", robot.scan_poses[1]);

  accepted("GoCalibPose 0", link.go_calib_pose(0));
  wait("in position at calibration pose 0", standing_at(0), 10.0);
  check_pose("GoCalibPose 0", kin::forward(robot.model.opw, robot.calib_poses[0]));

  const std::vector<drivers::PathPoint> path = test_path(robot);
  if (failed.empty() && !link.download_path(5, path)) failed = "download_path refused";
  wait(
      "path 5 acknowledged", [&] { return link.download_state() != drivers::DownloadState::Sending; }, 5.0);
  if (failed.empty() && link.download_state() != drivers::DownloadState::Acked) failed = "path 5 rejected";
  accepted("RunPath 5", link.run_path(5));
  wait(
      "path 5 done", [&] { return s.path_done && s.in_position && !s.moving && s.flange_valid; }, 20.0);
  if (failed.empty() && s.path_progress != path.size()) failed = "path progress wrong";
  {
    Pose last;
    last.t = path.back().p;
    last.R = path.back().q.toRotationMatrix();
    check_pose("RunPath 5", last * robot.tool.inverse());
  }

  accepted("Park", link.park());
  wait(
      "parked in the safe zone", [&] { return s.in_safe_zone && s.in_position && !s.busy; }, 10.0);

  accepted("Sterilise 300", link.sterilise(300));
  wait(
      "sterilising", [&] { return s.busy; }, 2.0);
  wait(
      "sterilised, in the safe zone", [&] { return !s.busy && s.in_safe_zone && s.in_position; }, 5.0);

  accepted("GoScanPose 0", link.go_scan_pose(0));
  wait(
      "moving to scan pose 0", [&] { return s.moving; }, 2.0);
  accepted("Stop", link.stop());
  wait(
      "stopped", [&] { return s.valid && !s.moving && !s.busy; }, 2.0);
  if (failed.empty() && s.in_position) failed = "in position after a Stop mid-move";

  accepted("ResetFault", link.reset_fault());
  accepted("RequestPose", link.request_pose());
  wait(
      "pose after RequestPose", [&] { return s.flange_valid; }, 2.0);

  if (!failed.empty()) return {false, failed};
  return {true, "all commands passed"};
}

}  // namespace ovicut::test
