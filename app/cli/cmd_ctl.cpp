// `ovicut ctl COMMAND`: one command to the running controller over its control
// socket (cfg.paths.control_socket). Exit: 0 accepted; 1 refused or no verdict
// within 1 s (pending); 2 unknown command; 4 no controller / no answer.
#include <iostream>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/control/control_client.hpp"
#include "app/control/control_request.hpp"

namespace ovicut::cli {
namespace {
constexpr int kTimeoutMs = 3000;

bool is_status(const std::string& s) {
  if (s.size() != 6) return false;
  for (std::size_t i = 0; i < 6; ++i)
    if ((s[i] | 0x20) != "status"[i]) return false;
  return true;
}
}  // namespace

int run_ctl(const config::CellConfig& cfg, const CtlOptions& o) {
  app::ControlCommand cmd{};
  const bool status = is_status(o.command);
  if (!status && !app::parse_control_command(o.command, cmd))
    throw InputError("ovicut ctl: unknown command '" + o.command +
                     "' (expected Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear or status)");
  const std::string& path = cfg.paths.control_socket;
  const std::string line = status ? std::string("status") : std::string(app::control_command_name(cmd));
  std::string reply;
  switch (app::send_control_command(path, line, reply, kTimeoutMs)) {
    case app::ControlSendResult::Ok:
      break;
    case app::ControlSendResult::NoController:
      std::cerr << "ovicut ctl: no controller running (nothing listens on " << path << ")\n";
      return kExitEnvironment;
    case app::ControlSendResult::Timeout:
      std::cerr << "ovicut ctl: the controller on " << path << " did not answer within " << kTimeoutMs / 1000 << " s\n";
      return kExitEnvironment;
    case app::ControlSendResult::IoError:
      std::cerr << "ovicut ctl: " << reply << "\n";
      return kExitEnvironment;
  }
  if (status) {
    if (!reply.empty() && reply.front() == '{') {
      std::cout << reply << "\n";
      return kExitOk;
    }
    std::cerr << "ovicut ctl: status: " << reply << "\n";
    return kExitEnvironment;
  }
  const std::size_t sp = reply.find(' ');
  const std::string verdict = reply.substr(0, sp);
  const std::string text = sp == std::string::npos ? std::string() : reply.substr(sp + 1);
  const std::string name = app::control_command_name(cmd);
  if (verdict == "ok") {
    std::cout << name << ": accepted" << (text.empty() ? "" : ": ") << text << "\n";
    return kExitOk;
  }
  if (verdict == "refused") {
    std::cerr << "ovicut ctl: " << name << " refused" << (text.empty() ? "" : ": ") << text << "\n";
    return kExitFailed;
  }
  if (verdict == "pending") {
    std::cerr << "ovicut ctl: " << name << " sent, no verdict yet: " << text << " (see ovicut status)\n";
    return kExitFailed;
  }
  if (verdict == "busy") {
    std::cerr << "ovicut ctl: the controller is busy: " << text << "\n";
    return kExitEnvironment;
  }
  std::cerr << "ovicut ctl: the controller answered: " << reply << "\n";
  return kExitBadInput;
}

}  // namespace ovicut::cli
