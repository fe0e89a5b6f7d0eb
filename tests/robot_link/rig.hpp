#pragma once
// The in-process test rig: RobotLink (endpoint 0) and RobotSimulator
// (endpoint 1) on a VirtualCanBus, plus a spy (endpoint 2) that records every
// frame and can inject its own; time is a ManualClock moved 1 ms per tick.
#include <cstdlib>
#include <functional>
#include <vector>

#include "hal/clock.hpp"
#include "link_fixture.hpp"
#include "sim/can/virtual_can_bus.hpp"

namespace ovicut::test {

inline sim::VirtualCanOptions rig_bus_options() {
  sim::VirtualCanOptions o;
  o.endpoints = 3;
  o.seed = 7;
  return o;
}

struct Rig {
  hal::ManualClock clock{hal::ms_to_ns(1000)};
  sim::VirtualCanBus bus{rig_bus_options()};
  TestGate gate;
  sim::RobotSimConfig rcfg;
  drivers::RobotLink link;
  sim::RobotSimulator robot;
  sim::VirtualCanEndpoint& spy;
  std::vector<hal::CanFrame> seen;
  bool link_running = true;

  explicit Rig(sim::RobotSimConfig rc = robot_config())
      : rcfg(std::move(rc)),
        link(link_config(), bus.endpoint(0), gate, 400, 0x5A),
        robot(rcfg, bus.endpoint(1)),
        spy(bus.endpoint(2)) {
    if (!link.configure()) std::abort();  // a rig that cannot configure tests nothing
    seen.reserve(200000);
  }

  hal::Nanos now() const { return clock.now(); }
  void tick() {
    clock.advance(hal::ms_to_ns(1));
    const hal::Nanos t = clock.now();
    bus.step(t);
    robot.step(t);
    if (link_running) link.step(t);
    hal::CanFrame f;
    while (spy.receive(f))
      if (seen.size() < seen.capacity()) seen.push_back(f);
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) tick();
  }
  // Ticks until pred() or `ms` have passed; true when pred() held.
  bool run_until(const std::function<bool()>& pred, int ms) {
    for (int i = 0; i < ms; ++i) {
      if (pred()) return true;
      tick();
    }
    return pred();
  }
  bool connect() {
    return run_until([&] { return link.status().valid && link.status().ready; }, 1000);
  }
  std::size_t count_seen(drivers::link::Function fn) const {
    std::size_t n = 0;
    for (const auto& f : seen)
      if (f.id == link.ids().id(fn)) ++n;
    return n;
  }
  bool accepted() {
    run_until([&] { return link.command_state() != drivers::CommandState::Pending; }, 2000);
    return link.command_state() == drivers::CommandState::Accepted;
  }
};

inline double rot_err(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

// The robot stands at scan/calibration target `target`, its flange pose reported.
inline bool standing_at(const drivers::RobotStatus& s, int target) {
  return s.valid && !s.moving && s.in_position && s.target == target && s.flange_valid && !s.busy;
}

}  // namespace ovicut::test
