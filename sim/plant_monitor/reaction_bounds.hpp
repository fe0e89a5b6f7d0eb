#pragma once
// The reaction bound of each must-stop rule (spec cell.md I1's E-stop and
// guard, I6, I7): the time from the cause's onset at the plant to both robots
// standing and the cutter coil off. Each is the time the controller needs to
// see the cause (the input debounce, the heartbeat timeout, the valve
// terminal's stale limit), plus two control periods (one to read it, one to
// write the reaction), plus the link's latency (a Stop frame to the robot and
// the robot's own cycle). With the valve terminal unreachable the controller
// cannot write the cutter coil: the terminal's own watchdog switches it off,
// so the cutter's bound is the watchdog's. docs/cell.md lists the numbers.
#include <algorithm>

#include "config/cell_config.hpp"
#include "hal/clock.hpp"

namespace ovicut::sim {

struct ReactionBounds {
  hal::Nanos period = hal::ms_to_ns(4);
  hal::Nanos link_latency = hal::ms_to_ns(4);
  hal::Nanos debounce = hal::ms_to_ns(20);
  hal::Nanos heartbeat_timeout = hal::ms_to_ns(500);
  hal::Nanos terminal_stale = hal::ms_to_ns(100);
  hal::Nanos watchdog = hal::ms_to_ns(1000);

  // I1: E-stop chain or guard not healthy.
  [[nodiscard]] hal::Nanos safety_input() const { return debounce + 2 * period + link_latency; }
  // I6: a robot's heartbeat lost.
  [[nodiscard]] hal::Nanos robot_silent() const { return heartbeat_timeout + 2 * period + link_latency; }
  // I6: the valve terminal unreachable: the robots, and the cutter (watchdog).
  [[nodiscard]] hal::Nanos terminal_robots() const { return terminal_stale + 2 * period + link_latency; }
  [[nodiscard]] hal::Nanos terminal_cutter() const { return watchdog + 2 * period; }
  // I7: clamp pressure, supply or a clamp's switches wrong while clamped.
  [[nodiscard]] hal::Nanos clamp_fault() const { return debounce + 2 * period + link_latency; }

  // From the cell's configuration; the link's latency is one control period
  // in the simulator (the virtual bus delivers at the next step).
  static ReactionBounds from_config(const config::CellConfig& c) {
    ReactionBounds b;
    b.period = hal::ms_to_ns(c.timing.control_period_ms);
    b.link_latency = b.period;
    b.debounce = hal::ms_to_ns(c.safety.debounce_ms);
    b.heartbeat_timeout = hal::ms_to_ns(std::max(c.scan_link.heartbeat_timeout_ms, c.cut_link.heartbeat_timeout_ms));
    b.terminal_stale = hal::ms_to_ns(c.valve_terminal.stale_ms);
    return b;
  }
};

}  // namespace ovicut::sim
