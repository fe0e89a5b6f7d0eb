// Golden frames: every robot-link frame pinned byte for byte to the tables
// of docs/robot-link.md. The expected bytes below were written out by hand
// from the doc (field by field, little-endian; byte 7 the CRC-8/AUTOSAR over
// the id big-endian and bytes 0..6, computed once outside the codebase), not
// produced by the codec. Each case encodes the message and compares, then
// decodes the bytes and compares the fields: a layout bug shared by the
// encoder and the decoder (which a round trip cannot see) fails here, as it
// would fail on the RAPID side.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "drivers/robot_link/protocol.hpp"

namespace ovicut::drivers::link {
namespace {

using Bytes = std::array<std::uint8_t, 8>;
const LinkIds kNode1{0x100, 1};

// CRC-8/AUTOSAR as the doc defines it (poly 0x2F, init 0xFF, xorout 0xFF),
// bit by bit: an independent check of the literal CRC bytes below.
std::uint8_t doc_crc8(std::uint32_t id, const Bytes& d) {
  std::array<std::uint8_t, 9> in{static_cast<std::uint8_t>(id >> 8), static_cast<std::uint8_t>(id & 0xFF)};
  for (int i = 0; i < 7; ++i) in[static_cast<std::size_t>(i) + 2] = d[static_cast<std::size_t>(i)];
  std::uint8_t c = 0xFF;
  for (std::uint8_t b : in) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = static_cast<std::uint8_t>((c & 0x80) ? (c << 1) ^ 0x2F : c << 1);
  }
  return static_cast<std::uint8_t>(c ^ 0xFF);
}

TEST(GoldenFrames, DocCrc8HasTheCheckValue) {
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  std::uint8_t c = 0xFF;
  for (std::uint8_t b : msg) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = static_cast<std::uint8_t>((c & 0x80) ? (c << 1) ^ 0x2F : c << 1);
  }
  EXPECT_EQ(c ^ 0xFF, 0xDF);
}

hal::CanFrame frame(std::uint32_t id, const Bytes& b) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data = b;
  return f;
}

template <typename M>
void expect_golden(const LinkIds& ids, const M& m, std::uint32_t id, const Bytes& bytes) {
  ASSERT_EQ(doc_crc8(id, bytes), bytes[7]) << "the golden bytes' own CRC";
  const hal::CanFrame f = encode(ids, m);
  EXPECT_EQ(f.id, id);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(f.rtr);
  EXPECT_EQ(f.data, bytes);
  M back{};
  ASSERT_EQ(decode(frame(id, bytes), ids, back), DecodeResult::Ok);
  EXPECT_EQ(encode(ids, back).data, bytes);
}

TEST(GoldenFrames, Command) {
  // seq 0x2A, GoScanPose (1), session 0x5C, arg 0x01020304 (int32 LE in 3..6)
  CommandFrame m{0x2A, RobotCommand::GoScanPose, 0x5C, 0x01020304};
  expect_golden(kNode1, m, 0x101, {0x2A, 0x01, 0x5C, 0x04, 0x03, 0x02, 0x01, 0x5E});
  CommandFrame d{};
  ASSERT_EQ(decode(frame(0x101, {0x2A, 0x01, 0x5C, 0x04, 0x03, 0x02, 0x01, 0x5E}), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.seq, 0x2A);
  EXPECT_EQ(d.cmd, RobotCommand::GoScanPose);
  EXPECT_EQ(d.session, 0x5C);
  EXPECT_EQ(d.arg, 0x01020304);
  // seq 255, RunPath (3), session 1, path 5
  expect_golden(kNode1, CommandFrame{0xFF, RobotCommand::RunPath, 1, 5}, 0x101,
                {0xFF, 0x03, 0x01, 0x05, 0x00, 0x00, 0x00, 0x57});
}

TEST(GoldenFrames, CommandOnAnotherBaseAndNode) {
  // base 0x200, node 15: id 0x200 + 16 * 0 + 15; Stop (6), seq 1, session 2
  expect_golden(LinkIds{0x200, 15}, CommandFrame{1, RobotCommand::Stop, 2, 0}, 0x20F,
                {0x01, 0x06, 0x02, 0x00, 0x00, 0x00, 0x00, 0xA7});
}

TEST(GoldenFrames, Ack) {
  // seq 0x2A, GoScanPose, result BadArgument (3), session 0x5C, 4..6 zero
  const Bytes b{0x2A, 0x01, 0x03, 0x5C, 0x00, 0x00, 0x00, 0x83};
  expect_golden(kNode1, AckFrame{0x2A, RobotCommand::GoScanPose, AckResult::BadArgument, 0x5C}, 0x111, b);
  AckFrame d{};
  ASSERT_EQ(decode(frame(0x111, b), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.result, AckResult::BadArgument);
  EXPECT_EQ(d.session, 0x5C);
}

TEST(GoldenFrames, Status) {
  // counter 0x80; ready | in position | in safe zone | path loaded = 0x4D;
  // fault 0; last seq 0x2A; target 3; progress 400 = 0x0190 (uint16 LE)
  using namespace status_bit;
  const Bytes b{0x80, 0x4D, 0x00, 0x2A, 0x03, 0x90, 0x01, 0x90};
  expect_golden(
      kNode1,
      StatusFrame{0x80, static_cast<std::uint8_t>(kReady | kInPosition | kInSafeZone | kPathLoaded), 0, 0x2A, 3, 400},
      0x121, b);
  StatusFrame d{};
  ASSERT_EQ(decode(frame(0x121, b), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.bits, 0x4D);
  EXPECT_EQ(d.progress, 400);
  EXPECT_EQ(d.target, 3);
  // counter 0x81, fault (bit5) with code 5 (robot E-stop)
  expect_golden(kNode1, StatusFrame{0x81, kFault, 5, 0x2A, 0, 0}, 0x121,
                {0x81, 0x20, 0x05, 0x2A, 0x00, 0x00, 0x00, 0x5D});
}

TEST(GoldenFrames, ControllerHeartbeat) {
  // counter 7, session 0x5C, flags: bit0 healthy
  expect_golden(kNode1, ControllerHeartbeatFrame{7, 0x5C, 1}, 0x131, {0x07, 0x5C, 0x01, 0x00, 0x00, 0x00, 0x00, 0x35});
}

TEST(GoldenFrames, PathControl) {
  // Begin: op 1, transfer 9, path 5, count 400 (uint16 LE in 3..4)
  const Bytes begin{0x01, 0x09, 0x05, 0x90, 0x01, 0x00, 0x00, 0xDA};
  expect_golden(kNode1, PathControlFrame{PathOp::Begin, 9, 5, 400, 0}, 0x141, begin);
  PathControlFrame d{};
  ASSERT_EQ(decode(frame(0x141, begin), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.count, 400);
  // End: op 2, CRC-32 0xDEADBEEF: bytes 0..1 in 3..4, bytes 2..3 in 5..6
  const Bytes end{0x02, 0x09, 0x05, 0xEF, 0xBE, 0xAD, 0xDE, 0xB7};
  expect_golden(kNode1, PathControlFrame{PathOp::End, 9, 5, 0, 0xDEADBEEFu}, 0x141, end);
  ASSERT_EQ(decode(frame(0x141, end), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.crc, 0xDEADBEEFu);
  // Abort: op 3, 3..6 zero
  expect_golden(kNode1, PathControlFrame{PathOp::Abort, 9, 5, 0, 0}, 0x141,
                {0x03, 0x09, 0x05, 0x00, 0x00, 0x00, 0x00, 0xA4});
}

TEST(GoldenFrames, PathAck) {
  // transfer 9, path 5, CrcMismatch (1), the robot's CRC-32 0x11223344 LE in 3..6
  const Bytes b{0x09, 0x05, 0x01, 0x44, 0x33, 0x22, 0x11, 0x91};
  expect_golden(kNode1, PathAckFrame{9, 5, PathResult::CrcMismatch, 0x11223344u}, 0x151, b);
  PathAckFrame d{};
  ASSERT_EQ(decode(frame(0x151, b), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.crc, 0x11223344u);
  EXPECT_EQ(d.result, PathResult::CrcMismatch);
}

TEST(GoldenFrames, Pose) {
  // pose seq 3, part 2 (z), -1500000 um = 0xFFE91CA0 (int32 LE in 2..5), byte 6 zero
  const Bytes b{0x03, 0x02, 0xA0, 0x1C, 0xE9, 0xFF, 0x00, 0xEF};
  expect_golden(kNode1, PoseFrame{3, 2, -1500000}, 0x161, b);
  PoseFrame d{};
  ASSERT_EQ(decode(frame(0x161, b), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.value, -1500000);
  EXPECT_EQ(d.part, 2);
}

TEST(GoldenFrames, PathData) {
  // waypoint 17, element 3 (qw): 17 << 3 | 3 = 0x008B (uint16 LE in 0..1);
  // value 1e9 = 0x3B9ACA00 (int32 LE in 2..5); transfer 9 in byte 6
  const Bytes b{0x8B, 0x00, 0x00, 0xCA, 0x9A, 0x3B, 0x09, 0x50};
  expect_golden(kNode1, PathDataFrame{17, 3, 1'000'000'000, 9}, 0x171, b);
  PathDataFrame d{};
  ASSERT_EQ(decode(frame(0x171, b), kNode1, d), DecodeResult::Ok);
  EXPECT_EQ(d.waypoint, 17);
  EXPECT_EQ(d.element, 3);
  EXPECT_EQ(d.value, 1'000'000'000);
  EXPECT_EQ(d.transfer, 9);
}

TEST(GoldenFrames, ABadCrcOrANonZeroReservedByteIsDropped) {
  ControllerHeartbeatFrame d{};
  EXPECT_EQ(decode(frame(0x131, {0x07, 0x5C, 0x01, 0x00, 0x00, 0x00, 0x00, 0x34}), kNode1, d), DecodeResult::BadCrc);
  Bytes reserved{0x07, 0x5C, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00};
  reserved[7] = doc_crc8(0x131, reserved);
  EXPECT_NE(decode(frame(0x131, reserved), kNode1, d), DecodeResult::Ok);
}

}  // namespace
}  // namespace ovicut::drivers::link
