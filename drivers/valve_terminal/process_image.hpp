#pragma once
// The valve terminal's process image: what the control cycle reads from it
// and writes to it, decoded from / encoded to the Modbus tables by
// ValveTerminal according to config::ModbusMap. Plain, trivially copyable
// values: they travel between threads through a seqlock.
#include <cstdint>
#include <type_traits>

#include "hal/clock.hpp"

namespace ovicut::drivers {

struct VtInputs {
  // False until the first complete read, while the terminal is unreachable,
  // and when the latest read is older than the stale limit: every other field
  // is then the last value read (or zero) and must not be trusted.
  bool valid = false;
  hal::Nanos stamp = 0;                   // monotonic time of the read these values came from
  bool clamp_closed[2] = {false, false};  // limit switches, clamp 1 and 2
  bool clamp_open[2] = {false, false};
  bool carcass_present = false;
  bool estop_ok = false;  // E-stop chain healthy
  bool guard_ok = false;  // guard closed and light curtain clear
  bool cutter_running = false;
  std::uint16_t supply_kpa = 0;
  std::uint16_t clamp_kpa[2] = {0, 0};
  // The holding register cfg.carcass_id.register_address when the carcass id
  // source is Register; 0 otherwise.
  std::uint16_t carcass_id = 0;
};

// Levels, not pulses: the valve terminal driver writes them as they are on
// every exchange, so nothing is ever replayed after a reconnect.
struct VtOutputs {
  bool clamp_close[2] = {false, false};  // solenoids of the 5/2 valves
  bool clamp_open[2] = {false, false};
  bool cutter_on = false;
};

static_assert(std::is_trivially_copyable_v<VtInputs>);
static_assert(std::is_trivially_copyable_v<VtOutputs>);

}  // namespace ovicut::drivers
