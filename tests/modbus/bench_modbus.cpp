// Modbus round trip to the valve-terminal simulator on loopback (a real
// libmodbus TCP server in this process, its own thread), and one full
// ValveTerminal exchange; median and p99 of the individual round trips, and
// heap allocations per iteration after start-up (goal 0).
// Run: build/<dir>/tests/modbus/bench_modbus --benchmark_repetitions=1
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "alloc_counter.hpp"
#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/linux/libmodbus_master.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"

namespace {
using namespace ovicut;

struct Loopback {
  config::CellConfig cfg;
  sim::ValveTerminalServer server{cfg.valve_terminal.map};
  hal::SystemClock clock;
  std::unique_ptr<hal::LibmodbusMaster> master;
  Loopback() {
    auto port = server.start();
    cfg.valve_terminal.port = port ? *port : 0;
    master = std::make_unique<hal::LibmodbusMaster>(drivers::libmodbus_options(cfg.valve_terminal), clock);
  }
};

void report(benchmark::State& state, std::vector<hal::Nanos>& t, std::size_t n, std::size_t allocs,
            std::size_t failures) {
  std::sort(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
  if (n > 0) {
    state.counters["median_us"] = static_cast<double>(t[n / 2]) / 1e3;
    state.counters["p99_us"] = static_cast<double>(t[std::min(n - 1, n * 99 / 100)]) / 1e3;
    state.counters["max_us"] = static_cast<double>(t[n - 1]) / 1e3;
  }
  state.counters["allocs_per_iter"] = static_cast<double>(allocs) / static_cast<double>(std::max<std::size_t>(n, 1));
  state.counters["failures"] = static_cast<double>(failures);
}

template <typename F>
void run(benchmark::State& state, Loopback& lb, F&& once) {
  std::vector<hal::Nanos> t(1'000'000);
  std::size_t n = 0, failures = 0;
  for (int k = 0; k < 100; ++k) (void)once();  // connect and warm up
  test::AllocCounter::reset();
  test::AllocCounter::arm();
  for (auto _ : state) {
    const hal::Nanos t0 = lb.clock.now();
    if (!once()) ++failures;
    if (n < t.size()) t[n++] = lb.clock.now() - t0;
  }
  test::AllocCounter::disarm();
  report(state, t, n, test::AllocCounter::allocations(), failures);
}

void BM_ReadInputRegisters(benchmark::State& state) {
  Loopback lb;
  std::array<std::uint16_t, 3> ir{};
  run(state, lb, [&] { return lb.master->read_input_registers(0, ir).has_value(); });
}
BENCHMARK(BM_ReadInputRegisters)->UseRealTime()->MinTime(2.0);

void BM_WriteCoils(benchmark::State& state) {
  Loopback lb;
  std::array<std::uint8_t, 5> coils{};
  run(state, lb, [&] { return lb.master->write_coils(0, coils).has_value(); });
}
BENCHMARK(BM_WriteCoils)->UseRealTime()->MinTime(2.0);

// One process-image exchange: DI + IR reads, coil write, heartbeat when due.
void BM_ValveTerminalExchange(benchmark::State& state) {
  Loopback lb;
  drivers::ValveTerminal vt(*lb.master, lb.cfg.valve_terminal, lb.cfg.carcass_id, lb.clock);
  if (!vt.configure()) state.SkipWithError("valve terminal: configure failed");
  run(state, lb, [&] { return vt.exchange_once(lb.clock.now()).has_value(); });
}
BENCHMARK(BM_ValveTerminalExchange)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
