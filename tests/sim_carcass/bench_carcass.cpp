// Benchmarks of the carcass and scanner models (docs/bench-carcass.md).
#include <benchmark/benchmark.h>

#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_pose_design.hpp"
#include "sim/scanner/scan_set.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace {
using namespace ovicut;

// All 25 scans of one carcass at the configured 2 mm spacing (two threads).
void BM_SimulateScans25(benchmark::State& st) {
  const auto cfg = sim::sim_test_config();
  sim::ScanSet set;
  std::uint64_t seed = 1;
  std::size_t points = 0;
  for (auto _ : st) {
    const auto carcass = sim::CarcassModel::random(seed);
    auto r = sim::simulate_scans(cfg, carcass, seed++, set);
    if (!r) st.SkipWithError(r.error().c_str());
    points = 0;
    for (const auto& c : set.clouds) points += c.size();
  }
  st.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_SimulateScans25)->Unit(benchmark::kMillisecond);

// One scan, one thread.
void BM_RenderOneScan(benchmark::State& st) {
  const auto cfg = sim::sim_test_config();
  const auto carcass = sim::CarcassModel::nominal();
  const sim::ScannerModel scanner(cfg.scanner, cfg.sim);
  cloud::PointCloud out(static_cast<std::size_t>(cfg.capacity.max_points_per_scan));
  const Pose T = sim::scanner_in_O2(cfg.sim, cfg.scan.poses[12].flange);
  for (auto _ : st) {
    auto r = scanner.render(carcass, T, 7, out);
    benchmark::DoNotOptimize(r);
  }
  st.counters["points"] = static_cast<double>(out.size());
  st.counters["rays"] = static_cast<double>(scanner.columns() * scanner.rows());
}
BENCHMARK(BM_RenderOneScan)->Unit(benchmark::kMillisecond);

void BM_RandomCarcass(benchmark::State& st) {
  std::uint64_t seed = 1;
  for (auto _ : st) benchmark::DoNotOptimize(sim::CarcassModel::random(seed++));
}
BENCHMARK(BM_RandomCarcass)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
