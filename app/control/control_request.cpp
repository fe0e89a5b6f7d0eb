#include "app/control/control_request.hpp"

#include <array>

namespace ovicut::app {
namespace {
constexpr std::array<const char*, kControlCommandCount> kNames = {"Reset",   "Start",     "Stop",  "Hold", "Unhold",
                                                                  "Suspend", "Unsuspend", "Abort", "Clear"};

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
}  // namespace

const char* control_command_name(ControlCommand c) {
  const auto i = static_cast<std::size_t>(c);
  return i < kNames.size() ? kNames[i] : "?";
}

bool parse_control_command(std::string_view s, ControlCommand& out) {
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    const std::string_view n = kNames[i];
    if (n.size() != s.size()) continue;
    bool same = true;
    for (std::size_t k = 0; k < n.size() && same; ++k) same = lower(n[k]) == lower(s[k]);
    if (same) {
      out = static_cast<ControlCommand>(i);
      return true;
    }
  }
  return false;
}

}  // namespace ovicut::app
