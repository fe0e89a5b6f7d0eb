#pragma once
// Reading the status file back (`ovicut status`, HMIs, tests) and printing it
// for people. Not for the cycle: allocates.
#include <cstdint>
#include <ostream>
#include <string>

#include "algo/base/expected.hpp"
#include "app/status/status_json.hpp"
#include "app/status/status_snapshot.hpp"

namespace ovicut::app {

struct StatusFile {
  StatusSnapshot snapshot;
  StatusMeta meta;
};

struct StatusReadError {
  enum Kind { Missing, Unreadable, Malformed } kind = Missing;
  std::string message;  // "PATH: what"
};

// Parses the status file at path. Missing: it does not exist. Malformed: not
// the JSON of status_json.hpp (a key missing or of the wrong type).
Expected<StatusFile, StatusReadError> read_status_file(const std::string& path);
// The same from the JSON text (e.g. the control server's `status` answer);
// `origin` names the source in messages.
Expected<StatusFile, StatusReadError> parse_status_json(const std::string& text, const std::string& origin);

// Is the writer still there? Gone when its pid no longer exists, or the file
// is older than 10 periods + 1 s at now_wall_ns. `why` gets one line if gone.
bool status_is_live(const StatusFile& f, std::int64_t now_wall_ns, std::string* why);

// Human-readable lines: state, mode, phase, carcass, alarms, counters, times.
void print_status(const StatusFile& f, std::int64_t now_wall_ns, std::ostream& out);

}  // namespace ovicut::app
