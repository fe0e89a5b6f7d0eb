#pragma once
// The scanner link's options from [scanner] (docs/scanner-link.md).
#include "config/cell_config.hpp"
#include "hal/linux/tcp_scanner.hpp"

namespace ovicut::drivers {

hal::TcpScannerOptions tcp_scanner_options(const config::ScannerConfig& cfg);

}  // namespace ovicut::drivers
