// The faults `ovicut sim --fault` takes, and the phase each is injected in.
#include "app/simulation/sim_cell.hpp"
#include "sim/valve_terminal/faults.hpp"

namespace ovicut::simulation {
namespace {
constexpr const char* kRobotFaults[] = {"heartbeat_stops", "command_refused", "stop_mid_path", "fault_reported"};
}  // namespace

std::vector<std::string> sim_fault_names() {
  std::vector<std::string> names;
  for (const char* n : sim::fault_names()) names.emplace_back(n);
  for (const char* r : kRobotFaults) {
    names.emplace_back(std::string("scan_robot.") + r);
    names.emplace_back(std::string("cut_robot.") + r);
  }
  names.emplace_back("scan_failed");
  names.emplace_back("plan_rejected");
  names.emplace_back("calibration_expired");
  names.emplace_back("calibration_expires");
  return names;
}

bool is_sim_fault(const std::string& name) {
  for (const auto& n : sim_fault_names()) {
    if (n == name) return true;
  }
  return false;
}

app::Phase default_fault_phase(const std::string& n) {
  using app::Phase;
  if (n == "clamp_stuck" || n == "limit_switch_stuck" || n == "calibration_expired") return Phase::None;
  if (n == "both_switches_on" || n == "supply_loss" || n == "slow_responses" || n == "scan_failed")
    return Phase::ScanMove;
  if (n == "carcass_absent" || n == "guard_open") return Phase::ScanSettle;
  if (n == "plan_rejected") return Phase::Clamp;
  if (n == "calibration_expires") return Phase::CutRun;  // the carcass being cut finishes  // before the first scan
  if (n.rfind("scan_robot.", 0) == 0) return Phase::ScanMove;
  return Phase::CutRun;  // pressure_loss, connection_drop, estop, cutter_fault, cut_robot.*
}

}  // namespace ovicut::simulation
