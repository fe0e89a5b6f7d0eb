#pragma once
// The valve-terminal simulator's faults, by name (`ovicut sim-valve-terminal
// --fault NAME`, `ovicut sim --fault NAME`). Clamp faults act on one clamp
// (clamp 1 unless told otherwise).
//   clamp_stuck        the clamp does not move (-> CLAMP_TIMEOUT on a command)
//   limit_switch_stuck the closed switch never makes (-> CLAMP_TIMEOUT when
//                      closing; injected while closed: the switch drops ->
//                      CLAMP_SENSOR_DISAGREE)
//   both_switches_on   both limit switches read on (-> CLAMP_SENSOR_DISAGREE)
//   pressure_loss      the clamp's pressure leaks away and never builds
//                      (-> PRESSURE_LOW)
//   supply_loss        the supply pressure falls to 0 within 0.2 s, clamp
//                      pressures follow (-> SUPPLY_LOW)
//   connection_drop    the server closes every client connection and every
//                      new one while active (-> VALVE_TERMINAL_LOST)
//   slow_responses     replies are delayed past the master's timeout
//                      (200 ms by default) (-> VALVE_TERMINAL_LOST)
//   estop              E-stop chain input off (-> ESTOP)
//   guard_open         guard input off (-> GUARD_OPEN)
//   carcass_absent     carcass-present input off
//   cutter_fault       the cutter never reports running (-> CUTTER_FAULT)
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace ovicut::sim {

enum class VtFault : std::uint8_t {
  ClampStuck,
  LimitSwitchStuck,
  BothSwitchesOn,
  PressureLoss,
  SupplyLoss,
  ConnectionDrop,
  SlowResponses,
  Estop,
  GuardOpen,
  CarcassAbsent,
  CutterFault,
};
inline constexpr std::size_t kVtFaultCount = 11;

inline constexpr std::array<const char*, kVtFaultCount> kVtFaultNames = {
    "clamp_stuck", "limit_switch_stuck", "both_switches_on", "pressure_loss",
    "supply_loss", "connection_drop",    "slow_responses",   "estop",
    "guard_open",  "carcass_absent",     "cutter_fault"};

inline std::span<const char* const> fault_names() { return kVtFaultNames; }
inline const char* to_string(VtFault f) { return kVtFaultNames[static_cast<std::size_t>(f)]; }
inline std::optional<VtFault> fault_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kVtFaultCount; ++i)
    if (name == kVtFaultNames[i]) return static_cast<VtFault>(i);
  return std::nullopt;
}

}  // namespace ovicut::sim
