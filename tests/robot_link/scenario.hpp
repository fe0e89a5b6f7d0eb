#pragma once
// The robot-link scenario shared by the two-process tests (UDP here, vcan in
// the qemu guest): every command against a RobotSimulator in another process.
#include <functional>
#include <string>

#include "drivers/robot_link/robot_link.hpp"
#include "sim/robot/robot_simulator.hpp"

namespace ovicut::test {

struct ScenarioResult {
  bool ok = false;
  std::string message;  // the step that failed, or "all commands passed"
};

// tick(): advance time (step the link, and whatever else runs in this
// process) and return the current time. Every wait is bounded.
ScenarioResult run_link_scenario(drivers::RobotLink& link, const sim::RobotSimConfig& robot,
                                 const std::function<hal::Nanos()>& tick);

}  // namespace ovicut::test
