#include "app/planning/plan_worker.hpp"

#include <chrono>
#include <cstdio>

#include "algo/cloud/merge.hpp"
#include "algo/cloud/rigid.hpp"
#include "app/support/atomic_file.hpp"
#include "app/planning/path_fit.hpp"
#include "app/planning/plan_json.hpp"
#include "app/planning/plan_params_from_config.hpp"
#include "app/planning/plan_rapid.hpp"
#include "app/planning/plan_svg.hpp"
#include "config/capacities.hpp"

namespace ovicut::app {

PlanWorker::PlanWorker(const config::CellConfig& cfg, const Pose& Y, std::string output_dir)
    : cfg_(cfg), out_dir_(std::move(output_dir)) {
  prm_ = plan_params_from_config(cfg, Y);
  if (!crop_set_from_config(cfg, crop_)) throw std::runtime_error("crop_boxes: too many boxes");
  grid_.reserve(prm_.max_voxels, static_cast<float>(prm_.voxel_mm));
  planner_ = std::make_unique<plan::Planner>(prm_);
  scanners_.reserve(prm_.max_scans);
  for (auto& v : transit_) v.resize(config::transit_points());
  for (auto& v : path_) v.resize(config::cut_path_points(cfg.capacity));
  thread_ = std::thread([this] { run(); });
}

PlanWorker::~PlanWorker() {
  quit_.store(true);
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool PlanWorker::submit(const PlanJob& job) {
  if (poll() != PlanStatus::Idle) return false;
  job_ = job;
  state_.store(static_cast<int>(PlanStatus::Busy), std::memory_order_release);
  job_ready_.store(true, std::memory_order_release);
  cv_.notify_one();  // never blocks; the worker also wakes on its own every 5 ms
  return true;
}

void PlanWorker::acknowledge() {
  const auto s = poll();
  if (s == PlanStatus::Done || s == PlanStatus::Failed) state_.store(static_cast<int>(PlanStatus::Idle));
}

std::span<const drivers::PathPoint> PlanWorker::transit(int i) const {
  const auto k = static_cast<std::size_t>(i);
  return {transit_[k].data(), transit_n_[k]};
}
std::span<const drivers::PathPoint> PlanWorker::path(int i) const {
  const auto k = static_cast<std::size_t>(i);
  return {path_[k].data(), path_n_[k]};
}

void PlanWorker::run() {
  while (!quit_.load()) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::milliseconds(5), [this] { return job_ready_.load() || quit_.load(); });
    }
    if (quit_.load()) break;
    if (!job_ready_.exchange(false)) continue;
    work();
  }
}

void PlanWorker::work() {
  const auto t0 = std::chrono::steady_clock::now();
  grid_.clear();
  cloud::MergeCounts counts;
  const std::size_t n = std::min(job_.scans.size(), job_.flange.size());
  scanners_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    cloud::merge_carcass_scan(job_.Y, job_.flange[i], job_.X, crop_, job_.scans[i].points(), grid_, counts);
    if (scanners_.size() < scanners_.capacity())
      scanners_.push_back(cloud::scan_to_base(job_.Y, job_.flange[i], job_.X));
  }
  planner_->prepare(grid_);
  // all poses or none: a pose left out would make what it sees look unseen
  if (scanners_.size() < n) scanners_.clear();
  planner_->set_scanners(scanners_);
  auto result = planner_->plan(counts.in);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  summary_ = PlanSummary{};
  summary_.points_in = counts.in;
  summary_.plan_time_ms = ms;
  if (!result) {
    std::snprintf(error_.data(), error_.size(), "%s", result.error().message.data());
    n_cuts_ = 0;
    state_.store(static_cast<int>(PlanStatus::Failed), std::memory_order_release);
    return;
  }
  const plan::Plan& p = **result;
  summary_.z_neck = p.landmarks.z_neck;
  summary_.z_foreleg = p.landmarks.z_foreleg;
  summary_.z_hindleg = p.landmarks.z_hindleg;
  summary_.points_used = p.points_used;
  summary_.cuts = plan::kCutCount;
  n_cuts_ = 0;
  for (int id : p.order) {
    const plan::Cut& c = p.cuts[static_cast<std::size_t>(id - 1)];
    const auto k = static_cast<std::size_t>(n_cuts_);
    // A path or transit that does not fit the reserved download is refused
    // by name: a cut is never shortened (config/capacities.hpp).
    if (!cut_fits(c, path_[k].size(), transit_[k].size(), error_)) {
      n_cuts_ = 0;
      state_.store(static_cast<int>(PlanStatus::Failed), std::memory_order_release);
      return;
    }
    ids_[k] = id;
    std::size_t t = 0;
    for (const auto& v : c.via) transit_[k][t++] = drivers::PathPoint{v.p, v.q};
    transit_[k][t++] = drivers::PathPoint{c.approach.p, c.approach.q};
    transit_n_[k] = t;
    std::size_t m = 0;
    path_[k][m++] = drivers::PathPoint{c.approach.p, c.approach.q};
    for (const auto& w : c.waypoints) path_[k][m++] = drivers::PathPoint{w.tcp, w.q};
    path_[k][m++] = drivers::PathPoint{c.retract.p, c.retract.q};
    path_n_[k] = m;
    ++n_cuts_;
  }
  if (!out_dir_.empty()) write_files(p, ms);
  state_.store(static_cast<int>(PlanStatus::Done), std::memory_order_release);
}

void PlanWorker::write_files(const plan::Plan& p, double ms) {
  const std::string base = out_dir_ + "/carcass-" + std::to_string(job_.carcass_id);
  bool ok = static_cast<bool>(write_file_atomically(base + ".plan.json", plan_json_text(p, ms)));
  ok = static_cast<bool>(write_file_atomically(
           base + ".plan.svg",
           plan_svg_text(p, planner_->filtered(), cfg_.name + ": carcass " + std::to_string(job_.carcass_id)))) &&
       ok;
  RapidOptions ro;
  ro.tool = cfg_.cutter.tool;
  ro.speed_mm_s = cfg_.cut_robot.speed_mm_s;
  ro.zone_mm = cfg_.cut_robot.zone_mm;
  ok = static_cast<bool>(write_file_atomically(base + ".plan.mod", plan_rapid_text(p, ro))) && ok;
  if (ok) written_.fetch_add(1);
}

}  // namespace ovicut::app
