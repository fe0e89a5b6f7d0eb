#pragma once
// The Cell's state as a StatusSnapshot for the HMI status file (no allocation).
#include "app/cell/cell.hpp"
#include "app/status/status_snapshot.hpp"

namespace ovicut::app {

void fill_status(const Cell& cell, const char* mode, double uptime_s, StatusSnapshot& out);

// The operator command of a control request.
Command to_cell_command(int control_command);

}  // namespace ovicut::app
