#include "app/control/control_dispatch.hpp"

#include <cstring>
#include <string_view>

#include "app/cell/cell_status.hpp"

namespace ovicut::app {
namespace {

bool alarm_active(const Cell& cell, const char* code) {
  for (std::size_t i = 0; i < cell.alarms().size(); ++i)
    if (std::strcmp(to_string(cell.alarms()[i].code), code) == 0) return true;
  return false;
}

}  // namespace

bool apply_control_request(Cell& cell, Journal* journal, const ControlRequest& r, hal::Nanos now, const char** why) {
  const char* reason = "";
  bool ok = false;
  if (r.command == ControlCommand::Acknowledge) {
    ok = alarm_active(cell, r.alarm);
    reason = ok ? "acknowledged" : "no such active alarm";
  } else if (r.command == ControlCommand::Calibrate) {
    ok = cell.request_calibration(&reason);
  } else if (r.command == ControlCommand::CalibrationRollback) {
    ok = cell.request_calibration_rollback(&reason);
  } else {
    ok = cell.command(to_cell_command(static_cast<int>(r.command)), &reason);
  }
  if (why != nullptr) *why = reason;
  if (journal == nullptr) return ok;
  JournalRecord rec;
  rec.type = RecordType::Command;
  rec.state = static_cast<std::uint8_t>(cell.state());
  rec.phase = static_cast<std::uint8_t>(cell.phase());
  rec.carcass_id = cell.carcass_id();
  rec.code = static_cast<std::uint16_t>(r.command);
  rec.mono_ns = now;
  rec.a = ok ? 1 : 0;
  // "Acknowledge PRESSURE_LOW from hmi 127.0.0.1:40122: accepted", truncated to fit.
  char text[kJournalTextSize];
  std::size_t n = 0;
  auto put = [&](std::string_view s) {
    for (char c : s)
      if (n + 1 < sizeof text) text[n++] = c;
  };
  put(control_command_name(r.command));
  if (r.alarm[0] != '\0') {
    put(" ");
    put(std::string_view(r.alarm, ::strnlen(r.alarm, sizeof r.alarm)));
  }
  put(" from ");
  put(r.source[0] != '\0' ? std::string_view(r.source, ::strnlen(r.source, sizeof r.source)) : "ctl");
  put(ok ? ": accepted" : ": refused, ");
  if (!ok) put(reason);
  rec.set_text(std::string_view(text, n));
  (void)journal->append(rec);
  journal->request_sync();
  return ok;
}

}  // namespace ovicut::app
