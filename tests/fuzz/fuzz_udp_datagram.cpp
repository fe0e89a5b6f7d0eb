// libFuzzer target: the CAN-over-UDP datagram decoder
// (hal/linux/udp_can_bus.hpp). A datagram accepted is exactly what the
// encoder makes of the decoded frame (canonical), with dlc <= 8.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hal/linux/udp_can_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ovicut::hal::CanFrame f;
  std::uint32_t counter = 0;
  if (!ovicut::hal::decode_udp_can(data, size, f, counter)) return 0;
  if (size != ovicut::hal::kUdpCanDatagramSize || f.dlc > 8) std::abort();
  std::uint8_t e[ovicut::hal::kUdpCanDatagramSize];
  ovicut::hal::encode_udp_can(f, counter, e);
  if (std::memcmp(data, e, sizeof e) != 0) std::abort();
  return 0;
}
