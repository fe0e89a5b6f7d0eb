#pragma once
// The status file's JSON (docs/services.md), one object on one line:
//
//   {"state":"Execute","mode":"production","phase":"scan","carcass_id":17,
//    "alarms":["PRESSURE_LOW"],"counters":{"carcasses_completed":16,
//    "carcasses_aborted":1,"cuts_done":112,"alarms_raised":3,"cycle_overruns":0,
//    "scanner_resent_packets":0,"scanner_missing_packets":0,"scanner_reconnects":0},
//    "last_cycle_time_s":41.2,"uptime_s":3600.5,
//    "compute_us":{"p99":85,"max":140},"sequence":9001,
//    "pid":1234,"written_at":"2026-12-13T10:00:00.123456789Z","period_ms":200}
//
// Formatting writes into a caller's buffer and never allocates (the writer
// thread and the control server use it in their loops).
#include <cstddef>
#include <cstdint>

#include "app/status/status_snapshot.hpp"

namespace ovicut::app {

// Who wrote the snapshot, and when.
struct StatusMeta {
  std::int64_t pid = 0;
  std::int64_t written_wall_ns = 0;  // CLOCK_REALTIME
  std::int64_t period_ms = 0;        // how often the file is rewritten
};

// Upper bound of the formatted JSON, newline included.
inline constexpr std::size_t kStatusJsonMax = 4096;

// Formats s and m as JSON ending in '\n' into buf. Returns the length, 0 if
// cap < kStatusJsonMax. Non-finite numbers are written as null.
std::size_t format_status_json(const StatusSnapshot& s, const StatusMeta& m, char* buf, std::size_t cap);

}  // namespace ovicut::app
