#pragma once
// DriverError: the drivers' one error. Every driver has the same lifecycle:
// construct (no I/O, no throw), configure() -> Expected<void, DriverError>
// at start-up, then step(now, ...) from the control cycle. configure() checks
// the configuration against what the driver can serve and does the driver's
// start-up bus set-up; its text names the configuration key. Fixed storage:
// no allocation, so a driver may also hand one back from step().
#include <array>
#include <cstdint>
#include <string_view>

namespace ovicut::drivers {

enum class DriverErrorCode : std::uint8_t {
  BadSetting,       // a value the driver cannot run with
  UnmappedAddress,  // a configured address has no place in the exchange
  AddressClash,     // two signals on one address
  Capacity,         // more than the driver (or its wire protocol) holds
  Bus,              // the bus refused the start-up set-up (filters)
  NotConfigured,    // used before configure() succeeded
};

const char* to_string(DriverErrorCode c);

struct DriverError {
  DriverErrorCode code = DriverErrorCode::BadSetting;
  std::array<char, 200> text{};  // NUL-terminated

  // printf-style text, cut at the buffer's size.
  [[gnu::format(printf, 2, 3)]] static DriverError make(DriverErrorCode code, const char* fmt, ...);
  [[nodiscard]] std::string_view message() const { return std::string_view(text.data()); }
};

}  // namespace ovicut::drivers
