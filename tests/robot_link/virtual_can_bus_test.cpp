// The in-process virtual CAN bus: delivery, filters, back-pressure, faults,
// determinism, no allocation after construction.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "sim/can/virtual_can_bus.hpp"

namespace ovicut::sim {
namespace {

hal::CanFrame frame(std::uint32_t id, std::uint8_t b0 = 0) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = b0;
  return f;
}

VirtualCanOptions opts(std::size_t n, std::size_t wire = 64, std::size_t rx = 16) {
  VirtualCanOptions o;
  o.endpoints = n;
  o.wire_capacity = wire;
  o.rx_capacity = rx;
  return o;
}

TEST(VirtualCanBus, DeliversToEveryOtherEndpointInOrderWithStamps) {
  VirtualCanBus bus(opts(3));
  for (std::uint8_t i = 0; i < 5; ++i) ASSERT_EQ(bus.endpoint(0).send(frame(0x123, i)), hal::SendResult::Sent);
  hal::CanFrame f;
  EXPECT_FALSE(bus.endpoint(1).receive(f));  // nothing before a step
  bus.step(1000);
  for (std::size_t e : {1u, 2u}) {
    for (std::uint8_t i = 0; i < 5; ++i) {
      ASSERT_TRUE(bus.endpoint(e).receive(f));
      EXPECT_EQ(f.data[0], i);
      EXPECT_EQ(f.stamp, 1000);
    }
    EXPECT_FALSE(bus.endpoint(e).receive(f));
  }
  EXPECT_FALSE(bus.endpoint(0).receive(f));  // not to itself
  EXPECT_EQ(bus.endpoint(0).counters().tx_frames, 5u);
  EXPECT_EQ(bus.endpoint(1).counters().rx_frames, 5u);
}

TEST(VirtualCanBus, LatencyAndDelay) {
  VirtualCanOptions o = opts(2);
  o.latency = 500;
  VirtualCanBus bus(o);
  CanFaults d;
  d.delay = 1000;
  bus.set_faults(0, d);
  ASSERT_EQ(bus.endpoint(0).send(frame(1)), hal::SendResult::Sent);
  hal::CanFrame f;
  bus.step(1499);
  EXPECT_FALSE(bus.endpoint(1).receive(f));
  bus.step(1500);
  ASSERT_TRUE(bus.endpoint(1).receive(f));
  EXPECT_EQ(f.stamp, 1500);
}

TEST(VirtualCanBus, FiltersAndInvalidFrames) {
  VirtualCanBus bus(opts(2));
  const hal::CanFilter flt[] = {{0x120, 0x7F0, false}};
  ASSERT_TRUE(bus.endpoint(1).set_filters(flt));
  (void)bus.endpoint(0).send(frame(0x125));
  (void)bus.endpoint(0).send(frame(0x135));
  hal::CanFrame ext = frame(0x125);
  ext.extended = true;
  (void)bus.endpoint(0).send(ext);
  hal::CanFrame bad = frame(0x800);  // 12 bits in a standard id
  EXPECT_EQ(bus.endpoint(0).send(bad), hal::SendResult::Error);
  bad = frame(1);
  bad.dlc = 9;
  EXPECT_EQ(bus.endpoint(0).send(bad), hal::SendResult::Error);
  bus.step(1);
  hal::CanFrame f;
  ASSERT_TRUE(bus.endpoint(1).receive(f));
  EXPECT_EQ(f.id, 0x125u);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(bus.endpoint(1).receive(f));
  EXPECT_EQ(bus.endpoint(0).counters().tx_errors, 2u);
}

TEST(VirtualCanBus, BackPressureAndReceiveOverrun) {
  VirtualCanBus bus(opts(2, 8, 4));
  int sent = 0;
  for (int i = 0; i < 20; ++i)
    if (bus.endpoint(0).send(frame(1)) == hal::SendResult::Sent) ++sent;
  EXPECT_EQ(sent, 7);  // wire capacity 8 keeps room for a duplicate
  EXPECT_EQ(bus.endpoint(0).counters().tx_no_room, 13u);
  bus.step(1);
  EXPECT_EQ(bus.endpoint(1).pending(), 4u);
  EXPECT_EQ(bus.endpoint(1).counters().rx_overruns, 3u);
}

TEST(VirtualCanBus, FaultsNextN) {
  VirtualCanBus bus(opts(2));
  CanFaults f;
  f.match_id = 0x100;
  f.match_mask = 0x7FF;
  f.drop_next = 1;
  f.corrupt_next = 1;
  f.duplicate_next = 1;
  bus.set_faults(0, f);
  (void)bus.endpoint(0).send(frame(0x200, 9));  // not matched
  (void)bus.endpoint(0).send(frame(0x100, 1));  // dropped
  (void)bus.endpoint(0).send(frame(0x100, 2));  // corrupted and duplicated
  (void)bus.endpoint(0).send(frame(0x100, 3));  // clean
  bus.step(1);
  std::vector<hal::CanFrame> got;
  hal::CanFrame r;
  while (bus.endpoint(1).receive(r)) got.push_back(r);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].data[0], 9);
  EXPECT_EQ(got[1].data, got[2].data);  // the duplicate is the same corrupted frame
  EXPECT_NE(got[1].data, frame(0x100, 2).data);
  int bits = 0;
  for (std::size_t i = 0; i < 8; ++i) bits += __builtin_popcount(got[1].data[i] ^ frame(0x100, 2).data[i]);
  EXPECT_EQ(bits, 1);
  EXPECT_EQ(got[3].data[0], 3);
  EXPECT_EQ(bus.stats().dropped, 1u);
  EXPECT_EQ(bus.stats().corrupted, 1u);
  EXPECT_EQ(bus.stats().duplicated, 1u);
}

TEST(VirtualCanBus, ReorderLetsLaterFramesOvertake) {
  VirtualCanBus bus(opts(2));
  CanFaults f;
  f.reorder_next = 1;
  f.reorder_hold = 10;
  bus.set_faults(0, f);
  for (std::uint8_t i = 0; i < 3; ++i) (void)bus.endpoint(0).send(frame(1, i));
  bus.step(10);
  hal::CanFrame r;
  std::vector<int> order;
  while (bus.endpoint(1).receive(r)) order.push_back(r.data[0]);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 0}));
}

TEST(VirtualCanBus, ProbabilisticFaultsAreDeterministicPerSeed) {
  auto run = [](std::uint64_t seed) {
    VirtualCanOptions o = opts(2, 4096, 4096);
    o.seed = seed;
    VirtualCanBus bus(o);
    CanFaults f;
    f.drop_p = 0.1;
    f.corrupt_p = 0.1;
    f.duplicate_p = 0.1;
    bus.set_faults(0, f);
    std::vector<std::uint8_t> out;
    for (int i = 0; i < 1000; ++i) (void)bus.endpoint(0).send(frame(1, static_cast<std::uint8_t>(i)));
    bus.step(1);
    hal::CanFrame r;
    while (bus.endpoint(1).receive(r)) out.push_back(static_cast<std::uint8_t>(r.data[0] ^ r.data[1]));
    return std::make_pair(out, bus.stats().dropped);
  };
  const auto a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(a.second, 60u);  // ~100 of 1000 dropped
  EXPECT_LT(a.second, 140u);
}

TEST(VirtualCanBus, BusOffAndBabbling) {
  VirtualCanBus bus(opts(3));
  bus.set_bus_off(1, true);
  EXPECT_EQ(bus.endpoint(1).state(), hal::BusState::BusOff);
  EXPECT_EQ(bus.endpoint(1).send(frame(1)), hal::SendResult::Error);
  (void)bus.endpoint(0).send(frame(2));
  bus.step(1);
  hal::CanFrame r;
  EXPECT_FALSE(bus.endpoint(1).receive(r));
  EXPECT_TRUE(bus.endpoint(2).receive(r));
  bus.set_bus_off(1, false);
  EXPECT_EQ(bus.endpoint(1).state(), hal::BusState::ErrorActive);
  bus.set_babbling(2, 0x001, 40);
  bus.step(2);
  EXPECT_EQ(bus.endpoint(0).pending(), 16u);  // full
  EXPECT_EQ(bus.endpoint(0).counters().rx_overruns, 24u);
}

TEST(VirtualCanBus, NoAllocationAfterConstruction) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "allocation counter unavailable (sanitizer build)";
  VirtualCanBus bus(opts(3, 256, 256));
  CanFaults f;
  f.duplicate_p = 0.2;
  f.reorder_p = 0.2;
  f.corrupt_p = 0.2;
  bus.set_faults(0, f);
  std::size_t got = 0;
  test::AllocScope scope;
  hal::CanFrame r;
  for (int t = 1; t <= 2000; ++t) {
    for (int i = 0; i < 50; ++i) (void)bus.endpoint(0).send(frame(1));
    bus.step(t * 1000000);
    while (bus.endpoint(1).receive(r)) ++got;
    while (bus.endpoint(2).receive(r)) ++got;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(got, 100000u);
}

}  // namespace
}  // namespace ovicut::sim
