// The robot link's frame codecs and checksums; the UDP datagram codec.
#include <gtest/gtest.h>

#include <cstring>

#include "drivers/robot_link/crc.hpp"
#include "drivers/robot_link/protocol.hpp"
#include "drivers/robot_link/wire_pose.hpp"
#include "hal/linux/udp_can_bus.hpp"

namespace ovicut::drivers::link {
namespace {

const LinkIds kIds{0x100, 3};

TEST(LinkCrc, CheckValues) {
  const char* s = "123456789";
  EXPECT_EQ(crc8(reinterpret_cast<const std::uint8_t*>(s), 9), 0xDF);          // CRC-8/AUTOSAR
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);  // CRC-32/ISO-HDLC
}

TEST(LinkIds, LayoutAndFunctionOf) {
  EXPECT_EQ(kIds.id(Function::Command), 0x103u);
  EXPECT_EQ(kIds.id(Function::Status), 0x123u);
  EXPECT_EQ(kIds.id(Function::PathData), 0x173u);
  hal::CanFrame f;
  f.id = 0x153;
  EXPECT_EQ(kIds.function_of(f), Function::PathAck);
  f.id = 0x154;  // node 4
  EXPECT_FALSE(kIds.function_of(f).has_value());
  f.id = 0x183;
  EXPECT_FALSE(kIds.function_of(f).has_value());
  EXPECT_TRUE(kIds.valid());
  EXPECT_FALSE((LinkIds{0x790, 1}).valid());
  EXPECT_FALSE((LinkIds{0x100, 0}).valid());
}

template <typename M>
M roundtrip(const M& m) {
  const hal::CanFrame f = encode(kIds, m);
  EXPECT_EQ(f.dlc, 8);
  M out{};
  EXPECT_EQ(decode(f, kIds, out), DecodeResult::Ok);
  return out;
}

TEST(LinkCodec, RoundTripEveryFrame) {
  const CommandFrame c = roundtrip(CommandFrame{17, RobotCommand::Sterilise, 9, 8000});
  EXPECT_EQ(c.seq, 17);
  EXPECT_EQ(c.cmd, RobotCommand::Sterilise);
  EXPECT_EQ(c.session, 9);
  EXPECT_EQ(c.arg, 8000);
  const AckFrame a = roundtrip(AckFrame{17, RobotCommand::RunPath, AckResult::NoPath, 9});
  EXPECT_EQ(a.result, AckResult::NoPath);
  const StatusFrame s = roundtrip(StatusFrame{200, status_bit::kFault | status_bit::kReady, 3, 17, 4, 399});
  EXPECT_EQ(s.counter, 200);
  EXPECT_EQ(s.fault_code, 3);
  EXPECT_EQ(s.progress, 399);
  const ControllerHeartbeatFrame h = roundtrip(ControllerHeartbeatFrame{255, 4, 1});
  EXPECT_EQ(h.counter, 255);
  const PathControlFrame b = roundtrip(PathControlFrame{PathOp::Begin, 5, 7, 400, 0});
  EXPECT_EQ(b.count, 400);
  const PathControlFrame e = roundtrip(PathControlFrame{PathOp::End, 5, 7, 0, 0xDEADBEEFu});
  EXPECT_EQ(e.crc, 0xDEADBEEFu);
  const PathAckFrame pa = roundtrip(PathAckFrame{5, 7, PathResult::CrcMismatch, 0x12345678u});
  EXPECT_EQ(pa.crc, 0x12345678u);
  const PathDataFrame d = roundtrip(PathDataFrame{8190, 6, -999999999, 5});
  EXPECT_EQ(d.waypoint, 8190);
  EXPECT_EQ(d.element, 6);
  EXPECT_EQ(d.value, -999999999);
  const PoseFrame p = roundtrip(PoseFrame{3, 2, -2147483647});
  EXPECT_EQ(p.value, -2147483647);
}

TEST(LinkCodec, RefusesMalformedFrames) {
  hal::CanFrame f = encode(kIds, CommandFrame{1, RobotCommand::Park, 1, 0});
  CommandFrame c;
  hal::CanFrame g = f;
  g.dlc = 7;
  EXPECT_EQ(decode(g, kIds, c), DecodeResult::BadFormat);
  g = f;
  g.rtr = true;
  EXPECT_EQ(decode(g, kIds, c), DecodeResult::BadFormat);
  g = f;
  g.extended = true;
  EXPECT_EQ(decode(g, kIds, c), DecodeResult::NotOurs);
  g = f;
  g.id = kIds.id(Function::Ack);  // a good payload under another id fails the CRC
  AckFrame a;
  EXPECT_EQ(decode(g, kIds, a), DecodeResult::BadCrc);
  // Field checks: seq 0, unknown command, fault bit without a code.
  EXPECT_EQ(decode(encode(kIds, CommandFrame{0, RobotCommand::Park, 1, 0}), kIds, c), DecodeResult::BadField);
  EXPECT_EQ(decode(encode(kIds, CommandFrame{1, static_cast<RobotCommand>(kMaxCommandCode + 1), 1, 0}), kIds, c),
            DecodeResult::BadField);
  EXPECT_EQ(decode(encode(kIds, CommandFrame{1, RobotCommand::Park, 1, -1}), kIds, c), DecodeResult::BadField);
  StatusFrame s;
  EXPECT_EQ(decode(encode(kIds, StatusFrame{1, status_bit::kFault, 0, 0, 0, 0}), kIds, s), DecodeResult::BadField);
  EXPECT_EQ(decode(encode(kIds, StatusFrame{1, status_bit::kMoving | status_bit::kInPosition, 0, 0, 0, 0}), kIds, s),
            DecodeResult::BadField);
  PathDataFrame d;
  EXPECT_EQ(decode(encode(kIds, PathDataFrame{0, 4, 1100000000, 1}), kIds, d), DecodeResult::BadField);  // |q| > 1
  EXPECT_EQ(decode(encode(kIds, PathDataFrame{0, 7, 0, 1}), kIds, d), DecodeResult::BadField);
}

TEST(LinkCodec, EveryOneAndTwoBitErrorIsCaught) {
  const hal::CanFrame frames[] = {
      encode(kIds, CommandFrame{42, RobotCommand::GoScanPose, 7, 3}),
      encode(kIds, StatusFrame{9, status_bit::kReady | status_bit::kInSafeZone, 0, 41, 2, 0}),
      encode(kIds, PathDataFrame{123, 3, 707106781, 8}),
      encode(kIds, PoseFrame{5, 1, 1234567}),
  };
  int tried = 0;
  for (const hal::CanFrame& f : frames) {
    for (int i = 0; i < 64; ++i) {
      for (int j = i; j < 64; ++j) {
        hal::CanFrame g = f;
        g.data[static_cast<std::size_t>(i / 8)] ^= static_cast<std::uint8_t>(1u << (i % 8));
        if (j != i) g.data[static_cast<std::size_t>(j / 8)] ^= static_cast<std::uint8_t>(1u << (j % 8));
        CommandFrame c;
        StatusFrame s;
        PathDataFrame d;
        PoseFrame p;
        EXPECT_NE(decode(g, kIds, c), DecodeResult::Ok);
        EXPECT_NE(decode(g, kIds, s), DecodeResult::Ok);
        EXPECT_NE(decode(g, kIds, d), DecodeResult::Ok);
        EXPECT_NE(decode(g, kIds, p), DecodeResult::Ok);
        ++tried;
      }
    }
  }
  EXPECT_EQ(tried, 4 * 64 * 65 / 2);
}

TEST(WirePose, ResolutionAndSign) {
  Pose p;
  p.R = Eigen::AngleAxisd(2.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  p.t = Vec3(1234.5678, -987.6543, 0.0004);
  const auto w = to_wire(p);
  ASSERT_TRUE(w.has_value());
  EXPECT_GE((*w)[3], 0);  // w >= 0
  const Pose back = from_wire(*w);
  EXPECT_LT((back.t - p.t).norm(), 0.001);
  EXPECT_LT(Eigen::AngleAxisd(back.R.transpose() * p.R).angle(), 1e-8);
  EXPECT_FALSE(to_wire(Vec3(3e6, 0, 0), Quat::Identity()).has_value());  // 3 km
  EXPECT_FALSE(to_wire(Vec3(0, 0, 0), Quat(0, 0, 0, 0)).has_value());
}

TEST(UdpDatagram, RoundTripAndRefusals) {
  hal::CanFrame f;
  f.id = 0x1ABCDEF;
  f.extended = true;
  f.dlc = 5;
  for (std::uint8_t i = 0; i < 5; ++i) f.data[i] = static_cast<std::uint8_t>(i + 1);
  std::uint8_t d[hal::kUdpCanDatagramSize];
  hal::encode_udp_can(f, 77, d);
  hal::CanFrame g;
  std::uint32_t n = 0;
  ASSERT_TRUE(hal::decode_udp_can(d, sizeof d, g, n));
  EXPECT_EQ(n, 77u);
  EXPECT_EQ(g.id, f.id);
  EXPECT_TRUE(g.extended);
  EXPECT_EQ(g.dlc, 5);
  EXPECT_EQ(g.data, f.data);
  EXPECT_FALSE(hal::decode_udp_can(d, sizeof d - 1, g, n));
  std::uint8_t e[sizeof d];
  std::memcpy(e, d, sizeof d);
  e[0] = 'X';
  EXPECT_FALSE(hal::decode_udp_can(e, sizeof e, g, n));
  std::memcpy(e, d, sizeof d);
  e[12] = 9;
  EXPECT_FALSE(hal::decode_udp_can(e, sizeof e, g, n));
  std::memcpy(e, d, sizeof d);
  e[22] = 1;  // data past dlc
  EXPECT_FALSE(hal::decode_udp_can(e, sizeof e, g, n));
  std::memcpy(e, d, sizeof d);
  e[13] = 0;  // standard id flag with a 25-bit id
  EXPECT_FALSE(hal::decode_udp_can(e, sizeof e, g, n));
}

}  // namespace
}  // namespace ovicut::drivers::link
