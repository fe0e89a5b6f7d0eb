// libFuzzer target: the robot link's frame decoders
// (drivers/robot_link/protocol.hpp). Input: 2 bytes id offset and flags,
// then up to 8 data bytes; flag 0x40 replaces byte 7 by the right CRC-8
// (doc: over the id big-endian and bytes 0..6) so that the field checks
// behind the CRC are reached. A frame any decoder accepts is exactly what the
// encoder makes of the decoded message; at most one decoder accepts it.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "drivers/robot_link/crc.hpp"
#include "drivers/robot_link/protocol.hpp"

namespace link = ovicut::drivers::link;

namespace {
const link::LinkIds kIds{0x100, 5};

template <typename M>
int check_one(const ovicut::hal::CanFrame& f) {
  M m{};
  if (link::decode(f, kIds, m) != link::DecodeResult::Ok) return 0;
  const ovicut::hal::CanFrame g = link::encode(kIds, m);
  if (g.id != f.id || g.dlc != f.dlc || g.data != f.data) std::abort();
  return 1;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  ovicut::hal::CanFrame f;
  f.id = 0x100u + (data[0] & 0x7Fu);
  f.extended = (data[0] & 0x80u) != 0;
  f.rtr = (data[1] & 0x10u) != 0;
  f.error = (data[1] & 0x20u) != 0;
  f.dlc = static_cast<std::uint8_t>(std::min<std::size_t>(data[1] & 0x0Fu, 8));
  const std::size_t n = std::min<std::size_t>(size - 2, f.data.size());
  std::memcpy(f.data.data(), data + 2, n);
  if ((data[1] & 0x40u) != 0) {
    std::uint8_t b[9] = {static_cast<std::uint8_t>(f.id >> 8), static_cast<std::uint8_t>(f.id & 0xFFu)};
    std::memcpy(b + 2, f.data.data(), 7);
    f.data[7] = link::crc8(b, sizeof b);
  }
  using namespace link;
  const int accepted = check_one<CommandFrame>(f) + check_one<AckFrame>(f) + check_one<StatusFrame>(f) +
                       check_one<ControllerHeartbeatFrame>(f) + check_one<PathControlFrame>(f) +
                       check_one<PathAckFrame>(f) + check_one<PathDataFrame>(f) + check_one<PoseFrame>(f);
  if (accepted > 1) std::abort();
  return 0;
}
