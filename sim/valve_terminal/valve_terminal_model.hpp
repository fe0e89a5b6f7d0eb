#pragma once
// ValveTerminalModel: the physics of the valve terminal and its two clamps
// (interfaces.md), holding the four Modbus tables that the server
// (ValveTerminalServer) and the in-process VirtualModbusMaster expose.
//
// - Bistable 5/2 valves: a solenoid on moves the spool; with both off the
//   spool stays; with both on it stays too (and i5_violations() counts the
//   steps that saw it).
// - Stroke 0.5 s between the limit switches, while the supply is >= 200 kPa.
// - Clamp pressure: 0 until the closed switch makes, then rises to
//   min(580, supply - 20) kPa within 0.25 s (the spec: within 0.3 s).
// - Supply 600 kPa. Cutter running 0.1 s after its coil, off at once.
// - Watchdog: when the heartbeat holding register has not changed for 1 s,
//   every coil is switched off (and kept off until it changes again).
// - Initial state: both clamps open, carcass present, E-stop chain and guard
//   healthy, cutter off, every register 0 but the pressures.
// Time is the caller's: step(now) integrates from the previous step. Not
// thread-safe (the server serialises access). No allocation after construction.
#include <array>
#include <cstdint>

#include "config/cell_config.hpp"
#include "hal/clock.hpp"
#include "sim/valve_terminal/faults.hpp"

namespace ovicut::sim {

struct VtModelParams {
  hal::Nanos stroke = hal::ms_to_ns(500);
  hal::Nanos pressure_rise = hal::ms_to_ns(250);
  double clamp_pressure_kpa = 580;
  double supply_kpa = 600;
  double min_motion_supply_kpa = 200;
  double leak_kpa_per_s = 2000;                  // pressure_loss
  hal::Nanos supply_decay = hal::ms_to_ns(200);  // supply_loss: 600 -> 0
  hal::Nanos watchdog = hal::ms_to_ns(1000);
  hal::Nanos cutter_spin_up = hal::ms_to_ns(100);
  std::uint16_t carcass_id_register = 1;  // holding register of set_carcass_id()
};

class ValveTerminalModel {
 public:
  static constexpr std::size_t kBits = 256;       // coils and discrete inputs 0..255
  static constexpr std::size_t kRegisters = 256;  // input and holding registers 0..255

  // Throws std::invalid_argument if an address of the map lies outside the tables.
  explicit ValveTerminalModel(const config::ModbusMap& map, hal::Nanos start = 0, const VtModelParams& p = {});

  void step(hal::Nanos now);
  [[nodiscard]] hal::Nanos now() const { return now_; }

  // Faults: active from time `at` (model time) until cleared.
  void inject(VtFault f, hal::Nanos at = 0, int clamp = 0);
  void clear(VtFault f);
  void clear_all();
  [[nodiscard]] bool active(VtFault f) const;  // at the last step's time

  // Test hooks (plant signals a test can set).
  void set_carcass_present(bool v) {
    carcass_present_ = v;
    refresh_inputs();
  }
  void set_estop_ok(bool v) {
    estop_ok_ = v;
    refresh_inputs();
  }
  void set_guard_ok(bool v) {
    guard_ok_ = v;
    refresh_inputs();
  }
  void set_carcass_id(std::uint16_t v) { set_holding(p_.carcass_id_register, v); }
  void set_holding(std::uint16_t address, std::uint16_t v) {
    if (address < kRegisters) holding_registers[address] = v;
  }

  // Observations.
  [[nodiscard]] double position(int clamp) const { return cl(clamp).pos; }  // 0 open .. 1 closed
  [[nodiscard]] double pressure(int clamp) const { return cl(clamp).pressure; }
  [[nodiscard]] double supply() const { return supply_; }
  [[nodiscard]] bool watchdog_tripped() const { return watchdog_tripped_; }
  [[nodiscard]] std::uint32_t watchdog_trips() const { return watchdog_trips_; }
  [[nodiscard]] std::uint32_t i5_violations() const { return i5_violations_; }
  [[nodiscard]] bool coil(std::uint16_t address) const { return address < kBits && coils[address] != 0; }
  [[nodiscard]] const config::ModbusMap& map() const { return map_; }

  // The Modbus tables, zero-based addresses. The server points a
  // modbus_mapping_t at them; the master writes coils and holding registers.
  std::array<std::uint8_t, kBits> coils{};
  std::array<std::uint8_t, kBits> discrete_inputs{};
  std::array<std::uint16_t, kRegisters> input_registers{};
  std::array<std::uint16_t, kRegisters> holding_registers{};

 private:
  struct Clamp {
    double pos = 0;  // 0 open, 1 closed
    bool spool_close = false;
    double pressure = 0;
  };
  struct Armed {
    bool armed = false;
    hal::Nanos at = 0;
    int clamp = 0;
  };
  [[nodiscard]] const Clamp& cl(int i) const { return clamps_[i == 1 ? 1 : 0]; }
  [[nodiscard]] bool active_on(VtFault f, int clamp) const;
  void refresh_inputs();

  config::ModbusMap map_;
  VtModelParams p_;
  hal::Nanos now_;
  std::array<Clamp, 2> clamps_{};
  std::array<Armed, kVtFaultCount> faults_{};
  double supply_;
  bool carcass_present_ = true, estop_ok_ = true, guard_ok_ = true;
  bool cutter_running_ = false;
  hal::Nanos cutter_on_since_ = -1;
  std::uint16_t last_heartbeat_ = 0;
  hal::Nanos heartbeat_changed_;
  bool watchdog_tripped_ = false;
  std::uint32_t watchdog_trips_ = 0;
  std::uint32_t i5_violations_ = 0;
};

}  // namespace ovicut::sim
