#pragma once
// A small deterministic random source for the simulator: splitmix64, with
// uniform and Gaussian draws implemented here (not <random>'s distributions,
// whose output differs between standard libraries), so a seed gives the same
// carcass and the same scans on every platform.
#include <cmath>
#include <cstdint>

namespace ovicut::sim {

// One step of splitmix64: also a good 64-bit hash for keyed streams.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(splitmix64(seed ^ 0x6F766963757431ull)) {}
  std::uint64_t next() {
    s_ += 0x9E3779B97F4A7C15ull;
    return splitmix64(s_);
  }
  // Uniform in [0, 1): the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller, one of the pair).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t s_;
};

}  // namespace ovicut::sim
