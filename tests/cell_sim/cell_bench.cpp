// Cell benchmark (docs/benchmarks.md, "cell"): the control cycle's compute
// time (median, p99, max) over whole simulated carcass cycles, the time spent
// in each step of the cycle (what bounds carcasses per hour), and the period
// jitter of a real-time run (sleep_until to each 4 ms deadline).
//
//   cell_bench [CARCASSES] [REALTIME_SECONDS]     (defaults 5 and 20)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "app/simulation/sim_cell.hpp"
#include "config/loader.hpp"

using namespace ovicut;

namespace {

struct Stats {
  double median = 0, p99 = 0, max = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, v.size() * 99 / 100)];
  s.max = v.back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const int carcasses = argc > 1 ? std::atoi(argv[1]) : 5;
  const double rt_seconds = argc > 2 ? std::atof(argv[2]) : 20.0;
  const auto cfg = config::load_embedded_sim();
  const double period_s = cfg.timing.control_period_ms / 1000.0;

  // 1. Simulated time, in process: compute time per cycle and time per step.
  {
    simulation::SimRunOptions o;
    o.carcasses = static_cast<std::uint32_t>(carcasses);
    o.valve_terminal = simulation::SimValveTerminal::InProcess;
    o.progress = false;
    std::map<std::string, double> step_s;
    o.on_step = [&](simulation::SimCell& s) { step_s[app::cycle_step(s.phase())] += period_s; };
    simulation::SimCell sim(cfg, o);
    sim.measure_steps = true;
    const auto r = sim.run();
    const Stats c = stats(r.step_compute_us);
    double cycle = 0;
    int done = 0;
    for (const auto& k : r.carcasses) {
      if (k.completed) cycle += k.cycle_time_s, ++done;
    }
    std::printf("carcasses %d, completed %d, %llu cycles of %.0f ms, %.0f s simulated in %.1f s\n", carcasses, done,
                static_cast<unsigned long long>(r.steps), period_s * 1000, r.sim_seconds, r.wall_seconds);
    std::printf("cycle compute time: median %.1f us, p99 %.1f us, max %.1f us\n", c.median, c.p99, c.max);
    if (done > 0) {
      const double mean = cycle / done;
      std::printf(
          "carcass cycle: mean %.1f s -> %.1f carcasses per hour (plus the hook's 2 s between carcasses: %.1f)\n", mean,
          3600.0 / mean, 3600.0 / (mean + 2.0));
    }
    std::printf("simulated time per cycle step, per carcass:\n");
    for (const auto& [name, t] : step_s) std::printf("  %-12s %7.1f s\n", name.c_str(), t / std::max(1, carcasses));
  }

  // 2. Real time: the period's jitter (lateness of each cycle's start
  // against its deadline), TCP valve terminal as in `ovicut sim --realtime`.
  if (rt_seconds > 0) {
    simulation::SimRunOptions o;
    o.carcasses = 1;
    o.valve_terminal = simulation::SimValveTerminal::Tcp;
    o.realtime = true;
    o.progress = false;
    o.max_sim_s_per_carcass = rt_seconds;
    std::vector<double> interval_us;
    interval_us.reserve(static_cast<std::size_t>(rt_seconds / period_s) + 16);
    auto last = std::chrono::steady_clock::time_point{};
    o.on_step = [&](simulation::SimCell&) {
      const auto now = std::chrono::steady_clock::now();
      if (last.time_since_epoch().count() != 0)
        interval_us.push_back(std::chrono::duration<double, std::micro>(now - last).count());
      last = now;
    };
    simulation::SimCell sim(cfg, o);
    (void)sim.run();
    std::vector<double> dev;
    dev.reserve(interval_us.size());
    for (double v : interval_us) dev.push_back(std::abs(v - period_s * 1e6));
    const Stats j = stats(dev);
    std::printf("real time, %.0f s: %zu periods, |period - %.0f ms|: median %.1f us, p99 %.1f us, max %.1f us\n",
                rt_seconds, interval_us.size(), period_s * 1000, j.median, j.p99, j.max);
  }
  return 0;
}
