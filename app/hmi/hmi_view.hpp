#pragma once
// What the page shows, as one JSON object (GET /api/events sends it on every
// change): the status file's JSON under "status", the device health, the
// alarm board, the commands the PackML table allows in the current state, and
// the carcass rate. Built on the HMI's watcher thread (allocates).
#include <string>
#include <vector>

#include "app/status/status_json.hpp"
#include "app/status/status_snapshot.hpp"
#include "app/hmi/alarm_board.hpp"

namespace ovicut::hmi {

struct ViewExtras {
  bool read_only = false;  // no token configured: no command is accepted
  double carcasses_per_hour = 0;
};

// The commands the state table allows in state `state` (a PackML state name).
std::vector<std::string> allowed_commands(const char* state);

std::string view_json(const app::StatusSnapshot& s, const app::StatusMeta& m, const std::vector<BoardAlarm>& alarms,
                      const ViewExtras& x);

}  // namespace ovicut::hmi
