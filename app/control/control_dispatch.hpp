#pragma once
// One operator command from the control channel applied to the cell and
// journaled with its source and verdict (`ctl`, or `hmi ADDRESS:PORT`), on
// the control cycle's thread: no allocation, no lock, no system call.
#include "app/cell/cell.hpp"
#include "app/control/control_request.hpp"
#include "app/journal/journal.hpp"

namespace ovicut::app {

// Applies r (a PackML command through the cell's table; Acknowledge accepted
// when the alarm is active) and appends a `command` record to journal (may be
// null): code = the command's index, a = 1 accepted / 0 refused, text =
// "Start from hmi 127.0.0.1:40122: accepted". *why gets the verdict's reason.
bool apply_control_request(Cell& cell, Journal* journal, const ControlRequest& r, hal::Nanos now, const char** why);

}  // namespace ovicut::app
