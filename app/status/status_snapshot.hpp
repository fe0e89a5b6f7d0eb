#pragma once
// StatusSnapshot: what an HMI sees of the running controller (docs/services.md).
// Trivially copyable and fixed in size: the control cycle fills one and
// publishes it (status_publisher.hpp) with no allocation.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace ovicut::app {

inline constexpr std::size_t kStatusNameSize = 16;
inline constexpr std::size_t kStatusMaxAlarms = 8;
inline constexpr std::size_t kStatusAlarmSize = 32;
inline constexpr std::size_t kStatusCalibrationSize = 96;

struct StatusSnapshot {
  char state[kStatusNameSize] = {};                      // PackML state name, e.g. "Execute"
  char mode[kStatusNameSize] = {};                       // "production", "calibration", ...
  char phase[kStatusNameSize] = {};                      // cycle phase name, e.g. "scan"; "" outside a cycle
  std::uint32_t carcass_id = 0;                          // 0: none in the cell
  std::uint32_t alarm_count = 0;                         // active alarms listed in alarms[0..count) (<= 8)
  char alarms[kStatusMaxAlarms][kStatusAlarmSize] = {};  // stable codes, e.g. "PRESSURE_LOW"
  char calibration[kStatusCalibrationSize] = {};         // "valid", or why production is refused
  std::uint64_t carcasses_completed = 0;
  std::uint64_t carcasses_aborted = 0;
  std::uint64_t cuts_done = 0;
  std::uint64_t alarms_raised = 0;
  std::uint64_t cycle_overruns = 0;  // control-cycle periods missed
  // The GenICam scanner's link (0 with the other transports): GVSP packets
  // received after a resend request, packets never received, reconnections.
  std::uint64_t scanner_resent_packets = 0;
  std::uint64_t scanner_missing_packets = 0;
  std::uint64_t scanner_reconnects = 0;
  double last_cycle_time_s = 0;  // the last finished carcass cycle
  double uptime_s = 0;
  double compute_p99_us = 0;  // control-cycle compute time
  double compute_max_us = 0;
  std::uint64_t sequence = 0;  // set by StatusPublisher::publish (count of publishes)

  // Device health for the HMI's page (not in the status file): 1 healthy.
  std::uint8_t valve_terminal_ok = 0;
  std::uint8_t scan_link_ok = 0;
  std::uint8_t cut_link_ok = 0;
  std::uint8_t scanner_ok = 0;  // no SCAN_FAILED active

  // Bounded, NUL-terminated copies; no allocation.
  void set_state(std::string_view s);
  void set_mode(std::string_view s);
  void set_phase(std::string_view s);
  void set_calibration(std::string_view s);
  void clear_alarms() { alarm_count = 0; }
  // false (and nothing added) when 8 are listed already.
  bool add_alarm(std::string_view code);
};
static_assert(std::is_trivially_copyable_v<StatusSnapshot>);

// Copies s into dst[0..n), truncated, NUL-terminated, zero-filled.
void copy_bounded(char* dst, std::size_t n, std::string_view s);

}  // namespace ovicut::app
