#include "app/mqtt/status_messages.hpp"

#include <cstring>
#include <string>

namespace ovicut::mqtt {
namespace {
std::string str(const char* p, std::size_t n) { return std::string(p, ::strnlen(p, n)); }
}  // namespace

nlohmann::json status_message(const app::StatusSnapshot& s) {
  nlohmann::json alarms = nlohmann::json::array();
  for (std::uint32_t i = 0; i < s.alarm_count && i < app::kStatusMaxAlarms; ++i)
    alarms.push_back(str(s.alarms[i], app::kStatusAlarmSize));
  return {{"state", str(s.state, app::kStatusNameSize)},
          {"unit_mode", str(s.mode, app::kStatusNameSize)},
          {"phase", str(s.phase, app::kStatusNameSize)},
          {"carcass_id", s.carcass_id},
          {"alarms", alarms},
          {"health",
           {{"valve_terminal", s.valve_terminal_ok != 0},
            {"scan_link", s.scan_link_ok != 0},
            {"cut_link", s.cut_link_ok != 0},
            {"scanner", s.scanner_ok != 0}}},
          {"calibration", str(s.calibration, app::kStatusCalibrationSize)}};
}

nlohmann::json counters_message(const app::StatusSnapshot& s) {
  const std::uint64_t processed = s.carcasses_completed + s.carcasses_aborted;
  const double per_hour = s.uptime_s > 0 ? static_cast<double>(processed) * 3600.0 / s.uptime_s : 0.0;
  return {{"ProdProcessedCount", processed},
          {"ProdDefectiveCount", s.carcasses_aborted},
          {"completed", s.carcasses_completed},
          {"aborted", s.carcasses_aborted},
          {"cuts_done", s.cuts_done},
          {"alarms_raised", s.alarms_raised},
          {"carcasses_per_hour", processed == 0 ? 0.0 : per_hour},
          {"last_cycle_time_s", s.last_cycle_time_s}};
}

}  // namespace ovicut::mqtt
