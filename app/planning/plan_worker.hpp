#pragma once
// PlanWorker: the PlanService of the running cell. Its own thread merges the
// scans Q_i = Y^-1 A_i X D_i into a voxel grid, runs the planner (algo/plan),
// converts the cuts into the robot link's tool-pose paths, and optionally
// writes the plan files (JSON, SVG, RAPID) of each carcass into a folder.
//
// All memory is reserved by the constructor from the configuration's
// capacities; the cycle's calls (submit, poll, acknowledge and the getters)
// never block and never allocate: the hand-over is one atomic state word.
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "algo/cloud/crop.hpp"
#include "algo/cloud/voxel_grid.hpp"
#include "algo/plan/planner.hpp"
#include "app/cell/plan_service.hpp"
#include "config/cell_config.hpp"

namespace ovicut::app {

class PlanWorker final : public PlanService {
 public:
  // Y: the calibration's base-to-base pose (the planner checks that the back
  // faces the scanning robot). output_dir: "" for no files; else
  // carcass-<id>.plan.json/.svg/.mod there.
  PlanWorker(const config::CellConfig& cfg, const Pose& Y, std::string output_dir);
  ~PlanWorker() override;
  PlanWorker(const PlanWorker&) = delete;
  PlanWorker& operator=(const PlanWorker&) = delete;

  bool submit(const PlanJob& job) override;
  PlanStatus poll() override { return static_cast<PlanStatus>(state_.load(std::memory_order_acquire)); }
  void acknowledge() override;
  [[nodiscard]] int cut_count() const override { return n_cuts_; }
  [[nodiscard]] int cut_id(int i) const override { return ids_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] std::span<const drivers::PathPoint> transit(int i) const override;
  [[nodiscard]] std::span<const drivers::PathPoint> path(int i) const override;
  [[nodiscard]] const PlanSummary& summary() const override { return summary_; }
  [[nodiscard]] const char* error() const override { return error_.data(); }
  // The last plan (valid while Done), for tests.
  [[nodiscard]] const plan::Plan& last_plan() const { return planner_->last(); }
  [[nodiscard]] std::uint64_t plans_written() const { return written_.load(); }

 private:
  void run();
  void work();
  void write_files(const plan::Plan& p, double ms);

  const config::CellConfig& cfg_;
  std::string out_dir_;
  plan::PlanParams prm_;
  cloud::CropSet crop_;
  cloud::VoxelGrid grid_;
  std::vector<Pose> scanners_;  // each scan's scanner pose in {O2}, for the tip check (reserved)
  std::unique_ptr<plan::Planner> planner_;
  PlanJob job_{};
  std::array<std::vector<drivers::PathPoint>, plan::kCutCount> transit_, path_;
  std::array<std::size_t, plan::kCutCount> transit_n_{}, path_n_{};
  std::array<int, plan::kCutCount> ids_{};
  int n_cuts_ = 0;
  PlanSummary summary_{};
  std::array<char, 256> error_{};
  std::atomic<int> state_{static_cast<int>(PlanStatus::Idle)};
  std::atomic<bool> job_ready_{false}, quit_{false};
  std::atomic<std::uint64_t> written_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  std::thread thread_;
};

}  // namespace ovicut::app
