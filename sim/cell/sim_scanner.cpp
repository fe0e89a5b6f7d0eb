#include "sim/cell/sim_scanner.hpp"

#include <cmath>

#include "algo/calib/so3.hpp"
#include "sim/robot/robot_simulator.hpp"

namespace ovicut::sim {

SimScanner::SimScanner(const config::CellConfig& cfg, const hal::Clock& clock, const RobotSimulator& scan_robot,
                       const RobotSimulator& cut_robot, hal::Nanos acquire)
    : cfg_(cfg),
      clock_(clock),
      scan_robot_(scan_robot),
      cut_robot_(cut_robot),
      acquire_(acquire),
      model_(cfg.scanner, cfg.sim),
      rng_(cfg.sim.seed * 7 + 3) {
  thread_ = std::thread([this] { run(); });
}

SimScanner::~SimScanner() {
  quit_.store(true);
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SimScanner::set_carcass(const CarcassModel* carcass) {
  wait();
  carcass_ = carcass;
}

Pose SimScanner::scanner_pose() const { return cfg_.sim.true_Y.inverse() * scan_robot_.flange() * cfg_.sim.true_X; }

bool SimScanner::trigger(cloud::PointCloud& out) {
  if (state_.load() != static_cast<int>(hal::ScanState::Idle)) return false;
  out_ = &out;
  target_job_ = false;
  T_O2_S_ = scanner_pose();
  due_ = clock_.now() + acquire_;
  state_.store(static_cast<int>(hal::ScanState::Busy));
  rendering_.store(true);
  job_.store(true);
  cv_.notify_one();
  return true;
}

bool SimScanner::trigger_target() {
  if (state_.load() != static_cast<int>(hal::ScanState::Idle)) return false;
  // The target on the cutting robot's flange, seen from the scanner: B = S^-1 T.
  const Pose T_O2_T = cut_robot_.flange() * cfg_.sim.true_Z;
  const Pose B = scanner_pose().inverse() * T_O2_T;
  // Seen only inside the working range and the field of view.
  const Vec3& p = B.t;
  const auto& sc = cfg_.scanner;
  target_seen_ = p.z() >= sc.range_min_mm && p.z() <= sc.range_max_mm &&
                 std::abs(std::atan2(p.x(), p.z())) <= deg2rad(sc.fov_h_deg) / 2 &&
                 std::abs(std::atan2(p.y(), p.z())) <= deg2rad(sc.fov_v_deg) / 2;
  std::normal_distribution<double> n(0.0, 1.0);
  const double sr = deg2rad(cfg_.calibration.noise_rot_deg), st = cfg_.calibration.noise_mm;
  const Vec3 w(sr * n(rng_), sr * n(rng_), sr * n(rng_));
  const Vec3 v(st * n(rng_), st * n(rng_), st * n(rng_));
  target_ = Pose{B.R * calib::so3_exp(w), B.t + v};
  target_job_ = true;
  due_ = clock_.now() + acquire_;
  state_.store(static_cast<int>(hal::ScanState::Busy));
  return true;
}

hal::ScanState SimScanner::poll() {
  const auto s = static_cast<hal::ScanState>(state_.load());
  if (s != hal::ScanState::Busy) return s;
  if (rendering_.load() || clock_.now() < due_) return s;
  const bool ok = target_job_ ? target_seen_ && !fail_next_ : (render_ok_.load() && !fail_next_);
  reason_ = ok            ? ""
            : fail_next_  ? "injected scan failure (simulator)"
            : target_job_ ? "target not seen"
                          : "render failed";
  fail_next_ = false;
  state_.store(static_cast<int>(ok ? hal::ScanState::Ready : hal::ScanState::Failed));
  if (ok && !target_job_) ++scans_;
  return static_cast<hal::ScanState>(state_.load());
}

void SimScanner::acknowledge() {
  const auto s = static_cast<hal::ScanState>(state_.load());
  if (s == hal::ScanState::Ready || s == hal::ScanState::Failed) state_.store(static_cast<int>(hal::ScanState::Idle));
}

void SimScanner::wait() {
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [this] { return !rendering_.load(); });
}

void SimScanner::run() {
  while (!quit_.load()) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::milliseconds(20), [this] { return job_.load() || quit_.load(); });
    }
    if (quit_.load()) break;
    if (!job_.exchange(false)) continue;
    bool ok = false;
    if (carcass_ != nullptr && out_ != nullptr) {
      auto r = model_.render(*carcass_, T_O2_S_, cfg_.sim.seed + scans_ * 7919u, *out_);
      ok = r.has_value();
    } else if (out_ != nullptr) {
      out_->clear();
      ok = true;  // an empty hook: an empty cloud
    }
    render_ok_.store(ok);
    {
      std::lock_guard<std::mutex> lock(mu_);
      rendering_.store(false);
    }
    done_cv_.notify_all();
  }
}

}  // namespace ovicut::sim
