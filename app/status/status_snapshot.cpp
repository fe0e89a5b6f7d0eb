#include "app/status/status_snapshot.hpp"

#include <algorithm>
#include <cstring>

namespace ovicut::app {

void copy_bounded(char* dst, std::size_t n, std::string_view s) {
  if (n == 0) return;
  const std::size_t k = std::min(s.size(), n - 1);
  std::memcpy(dst, s.data(), k);
  std::memset(dst + k, 0, n - k);
}

void StatusSnapshot::set_state(std::string_view s) { copy_bounded(state, sizeof state, s); }
void StatusSnapshot::set_mode(std::string_view s) { copy_bounded(mode, sizeof mode, s); }
void StatusSnapshot::set_phase(std::string_view s) { copy_bounded(phase, sizeof phase, s); }
void StatusSnapshot::set_calibration(std::string_view s) { copy_bounded(calibration, sizeof calibration, s); }

bool StatusSnapshot::add_alarm(std::string_view code) {
  if (alarm_count >= kStatusMaxAlarms) return false;
  copy_bounded(alarms[alarm_count], kStatusAlarmSize, code);
  ++alarm_count;
  return true;
}

}  // namespace ovicut::app
