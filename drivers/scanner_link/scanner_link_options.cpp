#include "drivers/scanner_link/scanner_link_options.hpp"

namespace ovicut::drivers {

hal::TcpScannerOptions tcp_scanner_options(const config::ScannerConfig& cfg) {
  hal::TcpScannerOptions o;
  o.host = cfg.host;
  o.port = static_cast<std::uint16_t>(cfg.port);
  o.timeout = hal::ms_to_ns(cfg.trigger_timeout_ms);
  return o;
}

}  // namespace ovicut::drivers
