#include "app/hmi/alarm_board.hpp"

#include <algorithm>
#include <cstring>

#include "app/safety/alarms.hpp"

namespace ovicut::hmi {

void AlarmBoard::update(const app::StatusSnapshot& s, std::int64_t now_wall_ns) {
  std::vector<std::string> codes;
  const std::uint32_t n = std::min<std::uint32_t>(s.alarm_count, app::kStatusMaxAlarms);
  for (std::uint32_t i = 0; i < n; ++i) codes.emplace_back(s.alarms[i], ::strnlen(s.alarms[i], app::kStatusAlarmSize));
  std::lock_guard<std::mutex> lock(mu_);
  std::erase_if(alarms_,
                [&](const BoardAlarm& a) { return std::find(codes.begin(), codes.end(), a.code) == codes.end(); });
  for (const std::string& c : codes) {
    if (std::any_of(alarms_.begin(), alarms_.end(), [&](const BoardAlarm& a) { return a.code == c; })) continue;
    BoardAlarm a;
    a.code = c;
    a.since_wall_ns = now_wall_ns;
    for (int k = 0; k < app::kAlarmCodeCount; ++k) {
      const auto& info = app::alarm_info(static_cast<app::AlarmCode>(k));
      if (c == info.code) {
        a.text = info.operator_text;
        a.reaction = app::to_string(info.reaction);
      }
    }
    alarms_.push_back(std::move(a));
  }
}

bool AlarmBoard::acknowledge(const std::string& code, const std::string& by) {
  std::lock_guard<std::mutex> lock(mu_);
  for (BoardAlarm& a : alarms_) {
    if (a.code != code) continue;
    if (!a.acknowledged) {
      a.acknowledged = true;
      a.acknowledged_by = by;
    }
    return true;
  }
  return false;
}

bool AlarmBoard::active(const std::string& code) const {
  std::lock_guard<std::mutex> lock(mu_);
  return std::any_of(alarms_.begin(), alarms_.end(), [&](const BoardAlarm& a) { return a.code == code; });
}

std::vector<BoardAlarm> AlarmBoard::alarms() const {
  std::lock_guard<std::mutex> lock(mu_);
  return alarms_;
}

}  // namespace ovicut::hmi
