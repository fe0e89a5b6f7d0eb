// `ovicut status`: prints the running controller's status file
// (cfg.paths.status). Exit 4 with one line when no controller is running.
#include <ctime>
#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/status/status_file_reader.hpp"

namespace ovicut::cli {

int run_status(const config::CellConfig& cfg, const StatusOptions&) {
  const std::string& path = cfg.paths.status;
  auto f = app::read_status_file(path);
  if (!f) {
    if (f.error().kind == app::StatusReadError::Missing)
      std::cerr << "ovicut status: no controller running (no status file " << path << ")\n";
    else
      std::cerr << "ovicut status: " << f.error().message << "\n";
    return kExitEnvironment;
  }
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  const std::int64_t now = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  std::string why;
  if (!app::status_is_live(*f, now, &why)) {
    std::cerr << "ovicut status: no controller running: " << path << ": " << why << "\n";
    return kExitEnvironment;
  }
  app::print_status(*f, now, std::cout);
  return kExitOk;
}

}  // namespace ovicut::cli
