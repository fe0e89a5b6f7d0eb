#pragma once
// The client side of the control channel (control_server.hpp): `ovicut ctl`,
// `ovicut status`, tests, an HMI's helper. Not for the cycle.
#include <string>

namespace ovicut::app {

enum class ControlSendResult {
  Ok,            // reply holds the server's answer line (without '\n')
  NoController,  // nothing listens on the socket (missing, or refused)
  Timeout,       // no whole answer within timeout_ms
  IoError,       // anything else; reply holds what went wrong
};

// Connects, sends `line` + '\n', reads one answer line. Bounded by timeout_ms
// in total; the server itself answers "pending" after ~1 s.
ControlSendResult send_control_command(const std::string& socket_path, const std::string& line, std::string& reply,
                                       int timeout_ms);

}  // namespace ovicut::app
