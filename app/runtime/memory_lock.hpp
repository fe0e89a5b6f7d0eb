#pragma once
// Locks the process's memory (mlockall, current and future mappings) at
// start-up, before the cell reserves its buffers: every reserved byte is then
// resident from the start, the control cycle takes no page fault, and the
// resident size is the same after the first carcass as after the thousandth
// (docs/services.md, "Memory"). Needs CAP_IPC_LOCK or an unlimited
// RLIMIT_MEMLOCK (the shipped systemd unit sets LimitMEMLOCK=infinity).
#include <string>

#include "algo/base/expected.hpp"

namespace ovicut::app {

// Locks, or says why not (nothing is locked then). Only tries when the
// memlock limit is unlimited or the process holds CAP_IPC_LOCK: with a finite
// limit, locking future mappings would make a later large reservation fail.
Expected<void, std::string> lock_process_memory();

}  // namespace ovicut::app
