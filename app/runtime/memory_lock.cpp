#include "app/runtime/memory_lock.hpp"

#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace ovicut::app {
namespace {

// CAP_IPC_LOCK (14) in the effective set: locking is then not bounded by
// RLIMIT_MEMLOCK. Root in a container may lack it.
bool can_lock_unbounded() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return false;
  char line[256];
  unsigned long long eff = 0;
  bool found = false;
  while (!found && std::fgets(line, sizeof line, f) != nullptr) found = std::sscanf(line, "CapEff: %llx", &eff) == 1;
  std::fclose(f);
  return found && (eff & (1ULL << 14)) != 0;
}

}  // namespace

Expected<void, std::string> lock_process_memory() {
  rlimit lim{};
  if (::getrlimit(RLIMIT_MEMLOCK, &lim) != 0)
    return unexpected(std::string("getrlimit(RLIMIT_MEMLOCK): ") + std::strerror(errno));
  if (lim.rlim_cur != RLIM_INFINITY && !can_lock_unbounded())
    return unexpected("RLIMIT_MEMLOCK is " + std::to_string(lim.rlim_cur / 1024) +
                      " kB, not unlimited (systemd: LimitMEMLOCK=infinity)");
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return unexpected(std::string("mlockall: ") + std::strerror(errno));
  return {};
}

}  // namespace ovicut::app
