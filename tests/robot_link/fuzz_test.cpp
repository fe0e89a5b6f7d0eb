// Bounded random fuzzing of every decoder (a fixed seed: reproducible, ~1 s).
// Properties: no crash; a frame is accepted only if it is exactly what the
// encoder makes of the decoded message (canonical, CRC and fields right); no
// mutation of a valid frame by 1-3 bit flips is ever accepted.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "drivers/robot_link/protocol.hpp"
#include "hal/linux/udp_can_bus.hpp"

namespace ovicut::drivers::link {
namespace {

const LinkIds kIds{0x100, 5};

template <typename M>
int check_one(const hal::CanFrame& f) {
  M m{};
  if (decode(f, kIds, m) != DecodeResult::Ok) return 0;
  const hal::CanFrame g = encode(kIds, m);
  EXPECT_EQ(g.id, f.id);
  EXPECT_EQ(g.data, f.data) << "accepted a frame the encoder would not make";
  EXPECT_EQ(g.dlc, f.dlc);
  return 1;
}

int check_all(const hal::CanFrame& f) {
  return check_one<CommandFrame>(f) + check_one<AckFrame>(f) + check_one<StatusFrame>(f) +
         check_one<ControllerHeartbeatFrame>(f) + check_one<PathControlFrame>(f) + check_one<PathAckFrame>(f) +
         check_one<PathDataFrame>(f) + check_one<PoseFrame>(f);
}

TEST(LinkFuzz, RandomFramesAreRejectedOrCanonical) {
  std::mt19937_64 rng(12345);
  int accepted = 0;
  for (int i = 0; i < 300000; ++i) {
    hal::CanFrame f;
    f.id = 0x100 + static_cast<std::uint32_t>(rng() % 0x80);  // mostly our ids, other nodes too
    f.dlc = static_cast<std::uint8_t>(rng() % 10 == 0 ? rng() % 9 : 8);
    f.rtr = rng() % 50 == 0;
    f.extended = rng() % 50 == 0;
    f.error = rng() % 50 == 0;
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    accepted += check_all(f);
    EXPECT_LE(check_all(f), 1);  // at most one decoder takes a frame
  }
  // With a CRC-8 about 1 in 256 random frames of our ids passes it; fields then filter more.
  EXPECT_LT(accepted, 300000 / 256 * 2);
}

TEST(LinkFuzz, MutatedValidFramesAreRejected) {
  std::mt19937_64 rng(777);
  int rejected = 0;
  for (int i = 0; i < 100000; ++i) {
    hal::CanFrame f;
    switch (rng() % 4) {
      case 0:
        f = encode(kIds, CommandFrame{static_cast<std::uint8_t>(1 + rng() % 255), RobotCommand::RunPath, 3,
                                      static_cast<std::int32_t>(rng() % 1000)});
        break;
      case 1:
        f = encode(kIds, StatusFrame{static_cast<std::uint8_t>(rng()), status_bit::kReady, 0, 1, 2,
                                     static_cast<std::uint16_t>(rng())});
        break;
      case 2:
        f = encode(kIds,
                   PathDataFrame{static_cast<std::uint16_t>(rng() % 8191), 2, static_cast<std::int32_t>(rng()), 4});
        break;
      default:
        f = encode(kIds, PoseFrame{static_cast<std::uint8_t>(1 + rng() % 255), 7, static_cast<std::int32_t>(rng())});
        break;
    }
    const int flips = 1 + static_cast<int>(rng() % 3);
    std::uint64_t done = 0;
    for (int k = 0; k < flips;) {
      const int bit = static_cast<int>(rng() % 64);
      if (done & (1ull << bit)) continue;
      done |= 1ull << bit;
      f.data[static_cast<std::size_t>(bit / 8)] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      ++k;
    }
    if (check_all(f) == 0) ++rejected;
  }
  EXPECT_EQ(rejected, 100000);  // CRC-8/AUTOSAR: Hamming distance 4 over 72 bits
}

TEST(LinkFuzz, UdpDatagramDecoder) {
  std::mt19937_64 rng(99);
  int accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    std::uint8_t d[32];
    for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    if (rng() % 2) {  // half of them start from a valid datagram, then damage it
      hal::CanFrame f;
      f.id = static_cast<std::uint32_t>(rng() % 0x800);
      f.dlc = static_cast<std::uint8_t>(rng() % 9);
      for (std::size_t k = 0; k < f.dlc; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
      hal::encode_udp_can(f, static_cast<std::uint32_t>(rng()), d);
      d[rng() % 24] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    const std::size_t n = rng() % 8 == 0 ? rng() % 33 : 24;
    hal::CanFrame g;
    std::uint32_t counter = 0;
    if (!hal::decode_udp_can(d, n, g, counter)) continue;
    ++accepted;
    std::uint8_t e[hal::kUdpCanDatagramSize];
    hal::encode_udp_can(g, counter, e);
    EXPECT_EQ(std::memcmp(d, e, sizeof e), 0) << "accepted a non-canonical datagram";
    EXPECT_LE(g.dlc, 8);
  }
  EXPECT_GT(accepted, 0);  // bit flips in the counter or data bytes stay valid: the link's CRC judges those
}

}  // namespace
}  // namespace ovicut::drivers::link
