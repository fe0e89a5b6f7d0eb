#include "app/hmi/hmi_view.hpp"

#include <cstring>
#include <nlohmann/json.hpp>

#include "app/cell/packml.hpp"

namespace ovicut::hmi {

std::vector<std::string> allowed_commands(const char* state) {
  std::vector<std::string> out;
  for (int k = 0; k < app::kStateCount; ++k) {
    const auto s = static_cast<app::State>(k);
    if (std::strcmp(app::to_string(s), state) != 0) continue;
    for (int c = 0; c < app::kCommandCount; ++c)
      if (app::after_command(s, static_cast<app::Command>(c)))
        out.emplace_back(app::to_string(static_cast<app::Command>(c)));
    if (app::accepts_calibration_request(s)) {
      out.emplace_back("Calibrate");
      out.emplace_back("CalibrationRollback");
    }
  }
  return out;
}

std::string view_json(const app::StatusSnapshot& s, const app::StatusMeta& m, const std::vector<BoardAlarm>& alarms,
                      const ViewExtras& x) {
  char buf[app::kStatusJsonMax];
  const std::size_t n = app::format_status_json(s, m, buf, sizeof buf);
  nlohmann::json j;
  j["status"] = nlohmann::json::parse(std::string_view(buf, n), nullptr, false);
  j["health"] = {{"valve_terminal", s.valve_terminal_ok != 0},
                 {"scan_link", s.scan_link_ok != 0},
                 {"cut_link", s.cut_link_ok != 0},
                 {"scanner", s.scanner_ok != 0}};
  nlohmann::json a = nlohmann::json::array();
  for (const BoardAlarm& b : alarms) {
    a.push_back({{"code", b.code},
                 {"text", b.text},
                 {"reaction", b.reaction},
                 {"since_ms", b.since_wall_ns / 1'000'000},
                 {"acknowledged", b.acknowledged},
                 {"acknowledged_by", b.acknowledged_by}});
  }
  j["alarms"] = a;
  j["allowed"] = allowed_commands(s.state);
  j["read_only"] = x.read_only;
  j["carcasses_per_hour"] = x.carcasses_per_hour;
  return j.dump();
}

}  // namespace ovicut::hmi
