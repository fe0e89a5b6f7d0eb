#pragma once
// InterlockMonitor: watches the simulated plant itself (the valve terminal's
// coils and clamps, the robots' motion) every step and counts every breach of
// the interlock table of spec cell.md, independent of what the controller
// believes. A rule about starting something (a robot leaving its safe zone, a
// coil switching on) is judged at the step it starts; the controller learns of
// an input change only through the bus, so a change younger than `latency`
// is not held against it.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/clock.hpp"

namespace ovicut::sim {
class ValveTerminalModel;
class RobotSimulator;
}  // namespace ovicut::sim

namespace ovicut::simulation {

struct PlantView {
  const sim::ValveTerminalModel* vt = nullptr;
  const sim::RobotSimulator* scan = nullptr;
  const sim::RobotSimulator* cut = nullptr;
  int min_clamp_kpa = 400;
  int min_supply_kpa = 450;
  bool calibration = false;
};

class InterlockMonitor {
 public:
  explicit InterlockMonitor(hal::Nanos latency = hal::ms_to_ns(60)) : latency_(latency) {}
  void step(hal::Nanos now, const PlantView& v);
  [[nodiscard]] std::uint64_t violations() const { return count_; }
  [[nodiscard]] const std::vector<std::string>& messages() const { return messages_; }

 private:
  void breach(hal::Nanos now, const char* rule, const char* what);
  struct Last {
    bool init = false;
    bool scan_safe = true, cut_safe = true, scan_moving = false, cut_moving = false;
    bool cutter = false, open1 = false, open2 = false;
    bool estop_ok = true, guard_ok = true;
    hal::Nanos safety_changed = 0;
  } last_;
  hal::Nanos latency_;
  std::uint64_t count_ = 0;
  std::vector<std::string> messages_;
};

}  // namespace ovicut::simulation
