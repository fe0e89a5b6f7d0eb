#pragma once
// JournalRecord: one entry of the carcass journal (docs/services.md). A fixed
// size, trivially copyable record, so the control cycle can hand it to the
// writer thread by plain copy, with no allocation.
//
// Field meanings are per record type; the journal only stores them. The
// conventions the controller follows (and the recovery rule relies on):
//   carcass_id  the carcass in the cell (0: none)
//   state       PackML state index of the controller's enum
//   phase       cycle phase index of the controller's enum
//   code        alarm code index (Alarm, AlarmCleared) or cut id (CutDone)
//   a, b        record-specific values (Plan: cuts planned, points used; ...)
//   text        NUL-terminated, e.g. the phase name, the alarm code string
//               (`PRESSURE_LOW`), a plan summary, the operator's alarm text
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace ovicut::app {

enum class RecordType : std::uint8_t {
  Startup,
  ModeChange,
  StateChange,
  CarcassStart,
  Phase,
  Plan,
  CutDone,
  Alarm,
  AlarmCleared,
  CarcassEnd,
  Calibration,
  Command,  // an operator command, its source and the verdict (control_dispatch.hpp)
};
inline constexpr std::size_t kRecordTypeCount = 12;

inline constexpr std::size_t kJournalTextSize = 96;

struct JournalRecord {
  RecordType type = RecordType::Startup;
  std::uint8_t state = 0;
  std::uint8_t phase = 0;
  std::uint16_t code = 0;
  std::uint32_t carcass_id = 0;
  std::int64_t wall_ns = 0;  // CLOCK_REALTIME ns since 1970; 0: append() stamps it
  std::int64_t mono_ns = 0;  // the controller's monotonic clock
  std::int32_t a = 0;
  std::int32_t b = 0;
  char text[kJournalTextSize] = {};

  // Copies s into text, truncated to fit, always NUL-terminated. No allocation.
  void set_text(std::string_view s);
};
static_assert(std::is_trivially_copyable_v<JournalRecord>);
static_assert(sizeof(JournalRecord) == 136);

// Lower-case names used on disk: startup, mode, state, carcass_start, phase,
// plan, cut_done, alarm, alarm_cleared, carcass_end, calibration, command.
const char* record_type_name(RecordType t);
// Inverse of record_type_name; false if the name is unknown.
bool parse_record_type(std::string_view name, RecordType& out);

}  // namespace ovicut::app
