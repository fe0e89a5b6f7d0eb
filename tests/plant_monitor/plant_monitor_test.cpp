// The plant monitor on a hand-set plant: rules fire from the plant's own
// coils and inputs, and a view without a valve terminal says what it could
// not watch.
#include <gtest/gtest.h>

#include "config/loader.hpp"
#include "sim/can/virtual_can_bus.hpp"
#include "sim/plant_monitor/plant_monitor.hpp"
#include "sim/robot/robot_simulator.hpp"
#include "sim/valve_terminal/valve_terminal_model.hpp"

using namespace ovicut;

namespace {

struct Plant {
  config::CellConfig cfg = config::load_embedded_sim();
  sim::VirtualCanBus can{sim::VirtualCanOptions{2, 256, 128, 0, 1}};
  sim::ValveTerminalModel vt{cfg.valve_terminal.map, 0};
  sim::RobotSimulator scan{sim::RobotSimConfig::scanning(cfg), can.endpoint(0)};
  sim::RobotSimulator cut{sim::RobotSimConfig::cutting(cfg), can.endpoint(1)};
  sim::PlantMonitor monitor{options()};
  hal::Nanos now = 0;

  sim::PlantMonitorOptions options() const {
    sim::PlantMonitorOptions o;
    o.bounds = sim::ReactionBounds::from_config(cfg);
    return o;
  }
  void run(int steps, bool with_terminal = true) {
    for (int i = 0; i < steps; ++i) {
      now += hal::ms_to_ns(4);
      vt.step(now);
      monitor.step(now, sim::PlantView{with_terminal ? &vt : nullptr, &scan, &cut, nullptr});
    }
  }
};

TEST(PlantMonitor, QuietPlantHasNoViolation) {
  Plant p;
  p.run(100);
  EXPECT_EQ(p.monitor.violations(), 0u);
  EXPECT_TRUE(p.monitor.coverage().complete());
}

TEST(PlantMonitor, BothSolenoidsAreI5) {
  Plant p;
  p.run(2);
  p.vt.coils[p.cfg.valve_terminal.map.clamp1_close] = 1;
  p.vt.coils[p.cfg.valve_terminal.map.clamp1_open] = 1;
  p.run(10);
  EXPECT_EQ(p.monitor.violations(sim::PlantRule::I5), 1u);  // once per time it happens
}

TEST(PlantMonitor, CutterWithTheRobotParkedIsI9) {
  Plant p;
  p.run(2);
  p.vt.coils[p.cfg.valve_terminal.map.cutter_on] = 1;
  p.run(2);
  EXPECT_EQ(p.monitor.violations(sim::PlantRule::I9), 1u);
  ASSERT_FALSE(p.monitor.messages().empty());
  EXPECT_NE(p.monitor.messages()[0].find("I9"), std::string::npos);
}

TEST(PlantMonitor, CutterLeftOnAfterAnEstopIsLate) {
  Plant p;
  p.run(2);
  p.vt.inject(sim::VtFault::Estop, p.now, 0);
  p.vt.coils[p.cfg.valve_terminal.map.cutter_on] = 1;  // and nobody switches it off
  p.run(20);                                           // 80 ms > the 32 ms bound
  EXPECT_GE(p.monitor.violations(sim::PlantRule::I1), 1u);
  ASSERT_FALSE(p.monitor.reactions().empty());
  EXPECT_LT(p.monitor.reactions()[0].reaction_ms, 0);  // never reached
}

TEST(PlantMonitor, WithoutTheTerminalItSaysWhatItCouldNotSee) {
  Plant p;
  p.run(10, false);
  const auto& c = p.monitor.coverage();
  EXPECT_FALSE(c.complete());
  EXPECT_EQ(c.list(sim::Watched::Not), "I1 I2 I4 I5 I7 I8 I9");
  EXPECT_EQ(c.list(sim::Watched::Partly), "I6 C1");
  EXPECT_NE(c.why.find("external valve terminal"), std::string::npos);
}

}  // namespace
