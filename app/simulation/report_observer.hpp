#pragma once
// ReportObserver: the simulator's progress on the terminal (one line per cycle
// step, each cut, each alarm) and the carcass list of the report.
#include <cstdio>
#include <vector>

#include "app/cell/cell.hpp"

namespace ovicut::simulation {

// Terminal progress and the report's carcass list.
class ReportObserver final : public app::CellObserver {
 public:
  // Room for the report's carcasses is reserved here: on_carcass_end runs on
  // the control cycle's thread, which must not allocate (an abandoned carcass
  // after a restart or a fault may add a few to the planned count).
  ReportObserver(bool progress, std::size_t carcasses) : progress_(progress) { results.reserve(carcasses + 8); }
  void on_state(app::State, app::State to, hal::Nanos now) override {
    if (progress_) std::fprintf(stderr, "[%8.2fs] state %s\n", hal::ns_to_s(now - t0), app::to_string(to));
  }
  void on_phase(app::Phase p, std::uint32_t carcass, int index, hal::Nanos now) override {
    const char* step = app::cycle_step(p);
    if (progress_ && (step != last_step_ || p == app::Phase::CutTransit)) {
      if (p == app::Phase::CutTransit) {
        std::fprintf(stderr, "[%8.2fs] carcass %u: cut %d\n", hal::ns_to_s(now - t0), carcass, index);
      } else if (p != app::Phase::CutSpinUp && p != app::Phase::CutRun && p != app::Phase::CutSpinDown) {
        std::fprintf(stderr, "[%8.2fs] carcass %u: %s\n", hal::ns_to_s(now - t0), carcass, step);
      }
    }
    last_step_ = step;
  }
  void on_alarm(const app::Alarm& a, const char* rule, const char* reason) override {
    if (progress_) {
      std::fprintf(stderr, "[%8.2fs] ALARM %s%s%s: %s%s%s\n", hal::ns_to_s(a.time - t0), app::to_string(a.code),
                   *rule != '\0' ? " " : "", rule, app::alarm_info(a.code).operator_text, *reason != '\0' ? " - " : "",
                   reason);
    }
  }
  void on_carcass_start(std::uint32_t, hal::Nanos) override {}
  void on_plan(std::uint32_t carcass, const app::PlanSummary& s, bool ok, const char* error) override {
    if (!progress_) return;
    if (ok) {
      std::fprintf(
          stderr,
          "            carcass %u: plan: z_neck %.1f, z_foreleg %.1f, z_hindleg %.1f mm, %llu points, %.0f ms\n",
          carcass, s.z_neck, s.z_foreleg, s.z_hindleg, static_cast<unsigned long long>(s.points_used), s.plan_time_ms);
    } else {
      std::fprintf(stderr, "            carcass %u: plan refused: %s\n", carcass, error);
    }
  }
  void on_cut_done(std::uint32_t, int, hal::Nanos) override {}
  void on_carcass_end(const app::CarcassResult& r, hal::Nanos now) override {
    results.push_back(r);
    if (progress_) {
      std::fprintf(stderr, "[%8.2fs] carcass %u %s: %d cuts, cycle %.1f s\n", hal::ns_to_s(now - t0), r.id,
                   r.completed ? "completed" : "aborted", r.cuts_done, r.cycle_time_s);
    }
  }
  std::vector<app::CarcassResult> results;
  hal::Nanos t0 = 0;

 private:
  bool progress_;
  const char* last_step_ = "";
};

}  // namespace ovicut::simulation
