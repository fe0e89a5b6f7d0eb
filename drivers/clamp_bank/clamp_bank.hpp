#pragma once
// ClampBank: the two pneumatic foreleg clamps, each on a bistable 5/2
// double-solenoid valve (interfaces.md). A state machine stepped by the
// control cycle; it reads the process image and writes only its four
// solenoid fields of VtOutputs.
//
// Per clamp:
//   Unknown  at start and after reset_faults(), until the switches are read:
//            open switch only -> Open, closed switch only -> Closed,
//            both -> Fault(SensorDisagree), none (mid-stroke) -> stays Unknown
//            (a command still moves it).
//   Closing  pulse the close solenoid for pulse_ms, then both off; the closed
//            switch must be on (and the open switch off) within
//            stroke_timeout_ms of the pulse start (else StrokeTimeout), then
//            the clamp pressure must reach min_clamp_pressure_kpa within
//            settle_ms of the closed switch (else PressureLow). -> Closed.
//   Closed   watched: pressure < minimum -> PressureLow; closed switch off or
//            open switch on with no command -> SensorDisagree.
//   Opening  pulse the open solenoid; open switch on (closed off) within the
//            stroke timeout -> Open, else StrokeTimeout.
//   Open     watched: closed switch on or open switch off with no command ->
//            SensorDisagree.
//   Fault    both solenoids off; latched until reset_faults().
// Everywhere: both switches on -> SensorDisagree. Supply below
// min_supply_pressure_kpa -> SupplyLow while Closing, Closed or Opening (air is
// needed to move or hold) and for a command given while it is low; an Open
// clamp is not faulted by supply alone (supply_ok() tells). Inputs invalid
// (terminal unreachable or stale) -> TerminalLost for every clamp that is not
// Unknown at rest; the bistable valves hold, the solenoids are written off.
//
// Debounce: the four limit switches pass an InputDebouncer each
// (debounce_ms, interfaces.md: 20 ms) before any of the rules above sees
// them, so a bounce shorter than the debounce (a single sample) raises no
// SensorDisagree and completes no stroke; the debounced values are
// switch_closed()/switch_open().
//
// I5: the two solenoids of one valve are never on together. By construction
// a clamp has at most one pulse; step() also checks its output and, should it
// ever find both on, switches both off, counts it (i5_violations()) and
// asserts in debug builds.
//
// Commands apply to both clamps; a command is taken at the next step(). A
// command the clamp already satisfies still pulses once after start-up and
// after reset_faults() (the spool may sit the other way: e.g. a stuck clamp
// whose valve was switched to close); otherwise it is a no-op. A
// command that reverses a moving clamp ends the running pulse in the same
// step the new one starts (never both on). Commands to a faulted clamp are
// ignored. No allocation anywhere after construction.
#include <array>
#include <cstdint>

#include "config/cell_config.hpp"
#include "algo/base/expected.hpp"
#include "drivers/driver_error.hpp"
#include "drivers/safety/input_debouncer.hpp"
#include "drivers/valve_terminal/process_image.hpp"
#include "hal/clock.hpp"

namespace ovicut::drivers {

enum class ClampState : std::uint8_t { Unknown, Open, Closing, Closed, Opening, Fault };
enum class ClampFault : std::uint8_t { None, StrokeTimeout, SensorDisagree, PressureLow, SupplyLow, TerminalLost };

const char* to_string(ClampState s);
const char* to_string(ClampFault f);
// The alarm each fault raises is the cell's business: app/safety/clamp_fault_alarm.hpp.

class ClampBank {
 public:
  static constexpr int kClamps = 2;

  // debounce_ms: [safety] debounce_ms, the input debounce of every digital input.
  explicit ClampBank(const config::ValveTerminalConfig& cfg, int debounce_ms = config::SafetyConfig{}.debounce_ms);
  // Start-up: refuses a stroke timeout that is not longer than the pulse plus
  // the debounce (a healthy clamp's closed switch could never be seen in
  // time, so every close would fault) and negative pressure limits.
  Expected<void, DriverError> configure() const;

  void command_close();
  void command_open();
  void step(hal::Nanos now, const VtInputs& in, VtOutputs& out);
  void reset_faults();  // every Fault clamp -> Unknown, re-read from its switches

  [[nodiscard]] ClampState state(int i) const { return c_[idx(i)].state; }
  [[nodiscard]] ClampFault fault(int i) const { return c_[idx(i)].fault; }
  [[nodiscard]] hal::Nanos fault_time(int i) const { return c_[idx(i)].fault_at; }
  [[nodiscard]] bool any_fault() const;
  [[nodiscard]] ClampFault first_fault() const;  // clamp 1's if faulted, else clamp 2's
  [[nodiscard]] bool all_closed() const;         // both Closed (switch confirmed, pressure reached)
  [[nodiscard]] bool all_open() const;
  // Both clamps Closed and their pressure at or above the minimum in the last step.
  [[nodiscard]] bool pressure_ok() const;
  [[nodiscard]] bool supply_ok() const { return supply_ok_; }
  [[nodiscard]] std::uint32_t i5_violations() const { return i5_violations_; }
  // The debounced limit switches of the last step.
  [[nodiscard]] bool switch_closed(int i) const { return sw_closed_[idx(i)].value(); }
  [[nodiscard]] bool switch_open(int i) const { return sw_open_[idx(i)].value(); }

 private:
  enum class Command : std::uint8_t { None, Close, Open };
  struct Clamp {
    ClampState state = ClampState::Unknown;
    ClampFault fault = ClampFault::None;
    hal::Nanos fault_at = 0;
    hal::Nanos move_start = 0;  // pulse start
    hal::Nanos switch_at = -1;  // closed switch made (Closing), -1 until then
    bool pulse_close = false, pulse_open = false;
    bool pressure_ok = false;
    Command last_pulse = Command::None;  // None: spool position not known
  };
  static std::size_t idx(int i) { return static_cast<std::size_t>(i < 0 ? 0 : (i > 1 ? 1 : i)); }
  void step_clamp(Clamp& c, int i, hal::Nanos now, const VtInputs& in, Command cmd);
  void set_fault(Clamp& c, ClampFault f, hal::Nanos now);

  hal::Nanos pulse_, stroke_timeout_, settle_;
  int min_clamp_kpa_, min_supply_kpa_;
  std::array<Clamp, kClamps> c_{};
  std::array<InputDebouncer, kClamps> sw_closed_, sw_open_;
  Command pending_ = Command::None;
  bool supply_ok_ = false;
  std::uint32_t i5_violations_ = 0;
};

}  // namespace ovicut::drivers
