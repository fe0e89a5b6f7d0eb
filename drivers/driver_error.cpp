#include "drivers/driver_error.hpp"

#include <cstdarg>
#include <cstdio>

namespace ovicut::drivers {

const char* to_string(DriverErrorCode c) {
  switch (c) {
    case DriverErrorCode::BadSetting:
      return "BAD_SETTING";
    case DriverErrorCode::UnmappedAddress:
      return "UNMAPPED_ADDRESS";
    case DriverErrorCode::AddressClash:
      return "ADDRESS_CLASH";
    case DriverErrorCode::Capacity:
      return "CAPACITY";
    case DriverErrorCode::Bus:
      return "BUS";
    case DriverErrorCode::NotConfigured:
      return "NOT_CONFIGURED";
  }
  return "?";
}

DriverError DriverError::make(DriverErrorCode code, const char* fmt, ...) {
  DriverError e;
  e.code = code;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(e.text.data(), e.text.size(), fmt, args);
  va_end(args);
  return e;
}

}  // namespace ovicut::drivers
