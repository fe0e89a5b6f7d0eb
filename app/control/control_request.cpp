#include "app/control/control_request.hpp"

#include <array>

namespace ovicut::app {
namespace {
constexpr std::array<const char*, kControlCommandCount> kNames = {
    "Reset",     "Start", "Stop",  "Hold",        "Unhold",    "Suspend",
    "Unsuspend", "Abort", "Clear", "Acknowledge", "Calibrate", "CalibrationRollback"};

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

namespace {
std::string_view next_word(std::string_view& s) {
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  std::size_t n = 0;
  while (n < s.size() && !blank(s[n])) ++n;
  const std::string_view w = s.substr(0, n);
  s.remove_prefix(n);
  return w;
}
void copy_to(char* dst, std::size_t cap, std::string_view s) {
  const std::size_t n = s.size() < cap - 1 ? s.size() : cap - 1;
  for (std::size_t i = 0; i < n; ++i) dst[i] = s[i];
  for (std::size_t i = n; i < cap; ++i) dst[i] = '\0';
}
}  // namespace

bool parse_control_line(std::string_view line, ControlRequest& out) {
  std::string_view rest = line;
  if (!parse_control_command(next_word(rest), out.command)) return false;
  copy_to(out.alarm, sizeof out.alarm, "");
  if (out.command == ControlCommand::Acknowledge) {
    const std::string_view code = next_word(rest);
    if (code.empty() || code.size() >= sizeof out.alarm) return false;
    for (char c : code)
      if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
    copy_to(out.alarm, sizeof out.alarm, code);
  }
  while (!rest.empty() && blank(rest.back())) rest.remove_suffix(1);
  const std::string_view from = next_word(rest);
  if (from.empty()) {
    copy_to(out.source, sizeof out.source, "ctl");
    return true;
  }
  while (!rest.empty() && blank(rest.front())) rest.remove_prefix(1);
  if (from != "from" || rest.empty() || rest.size() >= sizeof out.source) return false;
  for (char c : rest)
    if (c < ' ' || c > '~') return false;
  copy_to(out.source, sizeof out.source, rest);
  return true;
}

}  // namespace ovicut::app
