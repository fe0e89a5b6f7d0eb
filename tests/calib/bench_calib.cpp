// Calibration benchmark: the accuracy table (paper, robust and the
// maximum-likelihood reference on simulated cells) printed as markdown, then
// the solve-time benchmarks (Google Benchmark).
//   calib_bench [--cells=N] [--no-accuracy] [benchmark flags]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "algo/calib/closed_form.hpp"
#include "algo/calib/paper.hpp"
#include "algo/calib/robust.hpp"
#include "ml_reference.hpp"
#include "test_util.hpp"

using namespace ovicut;
using namespace ovicut::calib;

namespace {

struct Err {
  double rot = 0, mm = 0;
};
Err mean_err(const Estimate& e, const Estimate& t) {
  const Pose* a[3] = {&e.X, &e.Y, &e.Z};
  const Pose* b[3] = {&t.X, &t.Y, &t.Z};
  Err r;
  for (int k = 0; k < 3; ++k) {
    r.rot += test::rot_err_deg(*a[k], *b[k]) / 3;
    r.mm += test::trans_err_mm(*a[k], *b[k]) / 3;
  }
  return r;
}

void accuracy_table(int cells) {
  const double noise[3][2] = {{0.01, 0.02}, {0.05, 0.1}, {0.2, 0.5}};
  std::printf(
      "\n| n | noise deg / mm | outliers | paper deg | paper mm | robust deg | robust mm | ML deg | ML mm | "
      "robust/ML deg | robust/ML mm | outliers listed | false rejections | robust beats paper |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t n : {10u, 25u, 50u, 100u})
    for (int k = 0; k < 3; ++k)
      for (double out : {0.0, 0.1}) {
        Err P, R, M;
        std::size_t planted = 0, found = 0, falsep = 0, beats = 0, runs = 0, failures = 0;
        for (int c = 0; c < cells; ++c) {
          const std::uint64_t seed = 1000003ULL * n + 7919ULL * static_cast<std::uint64_t>(k) +
                                     (out > 0 ? 104729ULL : 0ULL) + static_cast<std::uint64_t>(c) * 31ULL + 1;
          auto set = test::make_set(seed, n, noise[k][0], noise[k][1], out);
          if (!set) continue;
          const NoiseModel nm{deg2rad(noise[k][0]), noise[k][1]};
          RobustOptions ro;
          ro.noise = nm;
          PaperOptions po;
          po.init = PaperInit::ClosedForm;
          po.noise = nm;
          auto r = solve_robust(set->measured.span(), ro);
          auto p = solve_paper(set->measured.span(), po);
          if (!r || !p) {
            ++failures;
            continue;
          }
          SampleSet inl;
          for (std::size_t i = 0; i < n; ++i)
            if (!set->outlier[i]) inl.push_back(set->measured[i]);
          const MlReport ml = ml_reference(inl.span(), set->truth, nm);
          const Err er = mean_err(r->est, set->truth), ep = mean_err(p->est, set->truth),
                    em = mean_err(ml.est, set->truth);
          R.rot += er.rot;
          R.mm += er.mm;
          P.rot += ep.rot;
          P.mm += ep.mm;
          M.rot += em.rot;
          M.mm += em.mm;
          beats += (er.rot <= ep.rot && er.mm <= ep.mm) ? 1 : 0;
          planted += set->outlier_count;
          for (auto i : r->outliers) (set->outlier[i] ? found : falsep) += 1;
          ++runs;
        }
        const double m = runs ? static_cast<double>(runs) : 1.0;
        char listed[32] = "-";
        if (planted)
          std::snprintf(listed, sizeof listed, "%.0f %%",
                        100.0 * static_cast<double>(found) / static_cast<double>(planted));
        std::printf(
            "| %zu | %.2f / %.2f | %.0f %% | %.4f | %.3f | %.4f | %.3f | %.4f | %.3f | %.2f | %.2f | %s | %zu | "
            "%zu/%zu%s |\n",
            n, noise[k][0], noise[k][1], out * 100, P.rot / m, P.mm / m, R.rot / m, R.mm / m, M.rot / m, M.mm / m,
            R.rot / M.rot, R.mm / M.mm, listed, falsep, beats, runs,
            failures ? (" (" + std::to_string(failures) + " failed)").c_str() : "");
        std::fflush(stdout);
      }
  // The paper from identity (it gives no start): how often it converges.
  int conv = 0, acc = 0, runs = 0;
  for (int c = 0; c < cells; ++c) {
    auto set = test::make_set(5000 + static_cast<std::uint64_t>(c), 50, 0.05, 0.1);
    PaperOptions po;
    auto p = solve_paper(set->measured.span(), po);
    if (!p) continue;
    ++runs;
    conv += p->converged ? 1 : 0;
    acc += mean_err(p->est, set->truth).rot < 1.0 ? 1 : 0;
  }
  std::printf("\npaper from identity, n = 50, 0.05 deg / 0.1 mm: %d of %d runs converged, %d within 1 deg\n", conv,
              runs, acc);
}

std::unique_ptr<sim::CalibSimSet> bench_set(std::size_t n) { return test::make_set(42, n, 0.05, 0.1, 0.0); }

void BM_Robust(benchmark::State& st) {
  auto set = bench_set(static_cast<std::size_t>(st.range(0)));
  auto out = std::make_unique<CalibOutcome>(unexpected(CalibError{}));
  for (auto _ : st) {
    *out = solve_robust(set->measured.span(), RobustOptions{});
    benchmark::DoNotOptimize(out->has_value());
  }
  st.counters["iterations"] = (*out)->iterations;
}
void BM_RobustOutliers(benchmark::State& st) {
  auto set = test::make_set(43, static_cast<std::size_t>(st.range(0)), 0.05, 0.1, 0.1);
  auto out = std::make_unique<CalibOutcome>(unexpected(CalibError{}));
  for (auto _ : st) {
    *out = solve_robust(set->measured.span(), RobustOptions{});
    benchmark::DoNotOptimize(out->has_value());
  }
  st.counters["iterations"] = (*out)->iterations;
}
// The prior 10x off in both directions' ratio: the noise estimation has to
// move further (more joint iterations).
void BM_RobustWrongPrior(benchmark::State& st) {
  auto set = bench_set(static_cast<std::size_t>(st.range(0)));
  auto out = std::make_unique<CalibOutcome>(unexpected(CalibError{}));
  RobustOptions o;
  o.noise = {deg2rad(0.5), 0.01};
  for (auto _ : st) {
    *out = solve_robust(set->measured.span(), o);
    benchmark::DoNotOptimize(out->has_value());
  }
  st.counters["iterations"] = (*out)->iterations;
}
void BM_ClosedFormStart(benchmark::State& st) {
  auto set = bench_set(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(closed_form(set->measured.span(), {}).has_value());
}
void BM_PaperClosedForm(benchmark::State& st) {
  auto set = bench_set(static_cast<std::size_t>(st.range(0)));
  auto out = std::make_unique<CalibOutcome>(unexpected(CalibError{}));
  PaperOptions po;
  po.init = PaperInit::ClosedForm;
  for (auto _ : st) {
    *out = solve_paper(set->measured.span(), po);
    benchmark::DoNotOptimize(out->has_value());
  }
  st.counters["epochs"] = (*out)->iterations;
}
void BM_PaperIdentity(benchmark::State& st) {
  auto set = bench_set(static_cast<std::size_t>(st.range(0)));
  auto out = std::make_unique<CalibOutcome>(unexpected(CalibError{}));
  for (auto _ : st) {
    *out = solve_paper(set->measured.span(), PaperOptions{});
    benchmark::DoNotOptimize(out->has_value());
  }
  st.counters["epochs"] = (*out)->iterations;
}
void BM_MlReference(benchmark::State& st) {
  auto set = bench_set(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(ml_reference(set->measured.span(), set->truth, NoiseModel{}).cost);
}

BENCHMARK(BM_Robust)->Arg(50)->Arg(500)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RobustOutliers)->Arg(50)->Arg(500)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RobustWrongPrior)->Arg(50)->Arg(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosedFormStart)->Arg(50)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperClosedForm)->Arg(50)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperIdentity)->Arg(50)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlReference)->Arg(50)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  int cells = 25;
  bool accuracy = true;
  int k = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--cells=", 8) == 0)
      cells = std::atoi(argv[i] + 8);
    else if (std::strcmp(argv[i], "--no-accuracy") == 0)
      accuracy = false;
    else
      argv[k++] = argv[i];
  }
  argc = k;
  if (accuracy) {
    const auto t0 = std::chrono::steady_clock::now();
    accuracy_table(cells);
    std::printf("accuracy table: %d cells per row, %.0f s\n\n", cells,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
