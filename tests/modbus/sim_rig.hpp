#pragma once
// The valve terminal in simulated time: model + VirtualModbusMaster +
// ValveTerminal (lockstep) + ClampBank + SafetyInputs, stepped at the 4 ms
// control period by a ManualClock. Every cycle checks I5 on the driver's
// outputs; the model counts I5 on the coils it receives.
#include <gtest/gtest.h>

#include <cstdlib>

#include "config/cell_config.hpp"
#include "drivers/clamp_bank/clamp_bank.hpp"
#include "drivers/safety/safety_inputs.hpp"
#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/clock.hpp"
#include "sim/valve_terminal/valve_terminal_model.hpp"
#include "sim/valve_terminal/virtual_modbus_master.hpp"

namespace ovicut::test {

struct SimRig {
  explicit SimRig(const config::CellConfig& c = config::CellConfig{})
      : cfg(c),
        model(cfg.valve_terminal.map, 0),
        master(model),
        vt(master, cfg.valve_terminal, cfg.carcass_id, clock),
        bank(cfg.valve_terminal),
        safety(cfg.safety) {
    // A rig whose map does not configure would test nothing: stop here.
    if (!vt.configure()) std::abort();
  }

  static constexpr hal::Nanos kPeriod = hal::ms_to_ns(4);

  void cycle() {
    clock.advance(kPeriod);
    const hal::Nanos now = clock.now();
    model.step(now);
    (void)vt.exchange_once(now);
    in = vt.inputs();
    safety.step(now, in);
    bank.step(now, in, out);
    for (int i = 0; i < 2; ++i)
      if (out.clamp_close[i] && out.clamp_open[i]) ++i5_seen;
    vt.set_outputs(out);
  }
  // Runs cycles until pred() or `limit` of simulated time; returns whether pred became true.
  template <typename Pred>
  bool run_until(Pred&& pred, hal::Nanos limit) {
    const hal::Nanos end = clock.now() + limit;
    while (clock.now() < end) {
      cycle();
      if (pred()) return true;
    }
    return false;
  }
  void run_for(hal::Nanos d) {
    const hal::Nanos end = clock.now() + d;
    while (clock.now() < end) cycle();
  }
  hal::Nanos now() const { return clock.now(); }

  config::CellConfig cfg;
  hal::ManualClock clock{0};
  sim::ValveTerminalModel model;
  sim::VirtualModbusMaster master;
  drivers::ValveTerminal vt;
  drivers::ClampBank bank;
  drivers::SafetyInputs safety;
  drivers::VtInputs in{};
  drivers::VtOutputs out{};
  int i5_seen = 0;
};

}  // namespace ovicut::test
