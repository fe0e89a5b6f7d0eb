// Time per call of the analytic kinematics (docs/bench-kinematics.md).
// Poses come from random in-limit joint vectors, cycled so the branch
// predictor sees varied input.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"

namespace {

using namespace ovicut;
using namespace ovicut::kin;

struct Arm {
  OpwParameters p;
  JointLimits lim;
};

Arm arm(int which) {
  return which == 0 ? Arm{irb1600_10_145_parameters(), irb1600_10_145_limits()}
                    : Arm{irb6700_200_260_parameters(), irb6700_200_260_limits()};
}

std::vector<Joints> joints(const JointLimits& lim, std::size_t n) {
  std::mt19937_64 rng(42);
  std::vector<Joints> out(n);
  for (auto& q : out)
    for (std::size_t i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lim.min[i], lim.max[i])(rng);
  return out;
}

std::vector<Pose> poses(const Arm& a, std::size_t n) {
  std::vector<Pose> out;
  for (const Joints& q : joints(a.lim, n)) out.push_back(forward(a.p, q));
  return out;
}

void BM_inverse(benchmark::State& st, int which) {
  const Arm a = arm(which);
  const auto ps = poses(a, 1024);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(inverse(a.p, ps[i++ & 1023]));
  }
}

void BM_forward(benchmark::State& st, int which) {
  const Arm a = arm(which);
  const auto qs = joints(a.lim, 1024);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(forward(a.p, qs[i++ & 1023]));
  }
}

void BM_inverse_nearest(benchmark::State& st, int which) {
  const Arm a = arm(which);
  const auto qs = joints(a.lim, 1024);
  std::vector<Pose> ps;
  for (const auto& q : qs) ps.push_back(forward(a.p, q));
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(inverse_nearest(a.p, a.lim, ps[k], qs[(k + 1) & 1023]));
  }
}

BENCHMARK_CAPTURE(BM_inverse, irb1600, 0);
BENCHMARK_CAPTURE(BM_inverse, irb6700, 1);
BENCHMARK_CAPTURE(BM_forward, irb1600, 0);
BENCHMARK_CAPTURE(BM_forward, irb6700, 1);
BENCHMARK_CAPTURE(BM_inverse_nearest, irb1600, 0);
BENCHMARK_CAPTURE(BM_inverse_nearest, irb6700, 1);

}  // namespace

BENCHMARK_MAIN();
