#include "app/journal/journal_record.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace ovicut::app {
namespace {
constexpr std::array<const char*, kRecordTypeCount> kNames = {
    "startup",  "mode",  "state",         "carcass_start", "phase",       "plan",
    "cut_done", "alarm", "alarm_cleared", "carcass_end",   "calibration", "command"};
}  // namespace

void JournalRecord::set_text(std::string_view s) {
  const std::size_t n = std::min(s.size(), kJournalTextSize - 1);
  std::memcpy(text, s.data(), n);
  std::memset(text + n, 0, kJournalTextSize - n);
}

const char* record_type_name(RecordType t) {
  const auto i = static_cast<std::size_t>(t);
  return i < kNames.size() ? kNames[i] : "unknown";
}

bool parse_record_type(std::string_view name, RecordType& out) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) {
      out = static_cast<RecordType>(i);
      return true;
    }
  }
  return false;
}

}  // namespace ovicut::app
