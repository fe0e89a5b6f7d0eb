// Frames per second through the virtual bus and the UDP transport, and a
// whole RobotLink + simulator control step; allocations per iteration after
// start-up are reported as counters (goal: 0). Run: docs/bench-can.md.
#include <benchmark/benchmark.h>

#include "alloc_counter.hpp"
#include "rig.hpp"
#include "hal/linux/udp_can_bus.hpp"
#include "sim/can/virtual_can_bus.hpp"

namespace {
using namespace ovicut;

hal::CanFrame frame() {
  hal::CanFrame f;
  f.id = 0x123;
  f.dlc = 8;
  return f;
}

void report_allocs(benchmark::State& state, std::size_t allocs) {
  state.counters["allocs_per_iter"] =
      benchmark::Counter(static_cast<double>(allocs), benchmark::Counter::kAvgIterations);
}

void BM_VirtualBus(benchmark::State& state) {
  sim::VirtualCanOptions o;
  o.endpoints = 2;
  o.wire_capacity = 1024;
  o.rx_capacity = 1024;
  sim::VirtualCanBus bus(o);
  const int batch = static_cast<int>(state.range(0));
  hal::Nanos t = 0;
  hal::CanFrame f = frame(), g;
  test::AllocCounter::reset();
  test::AllocCounter::arm();
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    for (int i = 0; i < batch; ++i) (void)bus.endpoint(0).send(f);
    bus.step(++t);
    while (bus.endpoint(1).receive(g)) benchmark::DoNotOptimize(g);
  }
  test::AllocCounter::disarm();
  state.SetItemsProcessed(state.iterations() * batch);
  report_allocs(state, test::AllocCounter::allocations());
}
BENCHMARK(BM_VirtualBus)->Arg(1)->Arg(64)->Arg(512);

void BM_UdpTransport(benchmark::State& state) {
  hal::SystemClock clock;
  hal::UdpCanBus a(clock), b(clock);
  if (!b.open("127.0.0.1:0", "127.0.0.1:0")) {
    state.SkipWithError("udp open");
    return;
  }
  if (!a.open("127.0.0.1:0", "127.0.0.1:" + std::to_string(b.local_port()))) {
    state.SkipWithError("udp open");
    return;
  }
  const int batch = static_cast<int>(state.range(0));
  hal::CanFrame f = frame(), g;
  std::int64_t got = 0;
  test::AllocCounter::reset();
  test::AllocCounter::arm();
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    int sent = 0;
    for (int i = 0; i < batch; ++i) sent += a.send(f) == hal::SendResult::Sent;
    for (int k = 0; k < sent;) {
      if (b.receive(g)) {
        ++k;
        ++got;
        continue;
      }
      if (!b.wait_readable(100)) break;  // a datagram lost: do not hang
    }
  }
  test::AllocCounter::disarm();
  state.SetItemsProcessed(got);
  report_allocs(state, test::AllocCounter::allocations());
}
BENCHMARK(BM_UdpTransport)->Arg(1)->Arg(32);

// One 1 ms tick of the whole rig (bus, simulator, link) while a path downloads
// and runs: the control-cycle cost of the robot link.
void BM_RobotLinkTick(benchmark::State& state) {
  test::Rig r;
  r.connect();
  const auto path = test::test_path(r.rcfg, 40);
  test::AllocCounter::reset();
  test::AllocCounter::arm();
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the benchmark loop idiom
    if (r.link.download_state() != drivers::DownloadState::Sending) (void)r.link.download_path(1, path);
    r.tick();
    r.seen.clear();
  }
  test::AllocCounter::disarm();
  state.SetItemsProcessed(state.iterations());
  report_allocs(state, test::AllocCounter::allocations());
}
BENCHMARK(BM_RobotLinkTick);

}  // namespace

BENCHMARK_MAIN();
