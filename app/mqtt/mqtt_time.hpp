#pragma once
// Wall-clock times in the payloads: ISO-8601 UTC with milliseconds.
#include <cstdint>
#include <string>

namespace ovicut::mqtt {

// "2026-12-18T14:20:21.123Z" from CLOCK_REALTIME ns since 1970.
std::string iso8601_ms(std::int64_t wall_ns);
std::int64_t wall_now_ns();

}  // namespace ovicut::mqtt
