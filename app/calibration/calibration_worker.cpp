#include "app/calibration/calibration_worker.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdarg>
#include <cstdio>

#include "algo/calib/paper.hpp"
#include "algo/calib/robust.hpp"
#include "app/calibration/calib_json.hpp"
#include "app/support/atomic_file.hpp"
#include "app/support/read_file.hpp"

namespace ovicut::app {

CalibrationWorker::CalibrationWorker(const config::CalibrationConfig& cfg, std::size_t capacity, std::string file)
    : cfg_(cfg),
      capacity_(std::min(capacity, calib::kMaxSamples)),
      file_(std::move(file)),
      samples_(std::make_unique<calib::SampleSet>()),
      outcome_(std::make_unique<calib::CalibOutcome>(unexpected(calib::CalibError{}))) {
  thread_ = std::thread([this] { run(); });
}

CalibrationWorker::~CalibrationWorker() {
  quit_.store(true);
  { std::lock_guard<std::mutex> lock(mu_); }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::string previous_calibration_file(const std::string& file) { return file + ".previous"; }

bool CalibrationWorker::submit_rollback() {
  if (poll() != CalibSolveState::Idle) return false;
  failure_ = CalibFailure::None;
  error_[0] = '\0';
  rollback_job_ = true;
  {
    std::lock_guard<std::mutex> lock(mu_);
    state_.store(static_cast<int>(CalibSolveState::Busy));
    job_.store(true);
  }
  cv_.notify_one();
  return true;
}

bool CalibrationWorker::submit(std::span<const calib::Sample> samples) {
  if (poll() != CalibSolveState::Idle || samples.size() > capacity_) return false;
  rollback_job_ = false;
  samples_->clear();
  for (const auto& s : samples) samples_->push_back(s);
  failure_ = CalibFailure::None;
  error_[0] = '\0';
  {
    std::lock_guard<std::mutex> lock(mu_);
    state_.store(static_cast<int>(CalibSolveState::Busy));
    job_.store(true);
  }
  cv_.notify_one();
  return true;
}

void CalibrationWorker::acknowledge() {
  const auto s = poll();
  if (s == CalibSolveState::Done || s == CalibSolveState::Failed) state_.store(static_cast<int>(CalibSolveState::Idle));
}

void CalibrationWorker::wait() const {
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [this] { return poll() != CalibSolveState::Busy; });
}

void CalibrationWorker::fail(CalibFailure f, const char* fmt, ...) {
  failure_ = f;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(error_.data(), error_.size(), fmt, ap);
  va_end(ap);
}

void CalibrationWorker::run() {
  while (!quit_.load()) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return job_.load() || quit_.load(); });
    }
    if (quit_.load()) break;
    if (!job_.exchange(false)) continue;
    result_ = CalibRunResult{};
    if (rollback_job_)
      rollback();
    else
      solve();
    {
      std::lock_guard<std::mutex> lock(mu_);
      state_.store(static_cast<int>(failure_ == CalibFailure::None ? CalibSolveState::Done : CalibSolveState::Failed));
    }
    done_cv_.notify_all();
  }
}

void CalibrationWorker::solve() {
  const calib::NoiseModel nm{deg2rad(std::max(cfg_.noise_rot_deg, 1e-4)), std::max(cfg_.noise_mm, 1e-3)};
  const auto t0 = std::chrono::steady_clock::now();
  if (cfg_.method == "paper") {
    calib::PaperOptions po;
    po.mu = cfg_.mu;
    po.m = cfg_.svrg_m;
    po.eta0 = cfg_.eta0;
    po.max_iterations = cfg_.max_iterations;
    po.tolerance = cfg_.tolerance;
    po.noise = nm;
    *outcome_ = calib::solve_paper(samples_->span(), po);
  } else {
    calib::RobustOptions ro;
    ro.noise = nm;
    *outcome_ = calib::solve_robust(samples_->span(), ro);
  }
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
  if (!*outcome_) {
    const auto m = outcome_->error().message();
    fail(CalibFailure::SolveFailed, "calibration solve (%s) failed: %.*s", cfg_.method.c_str(),
         static_cast<int>(m.size()), m.data());
    return;
  }
  const calib::CalibResult& r = **outcome_;
  CalibFile f = calib_file_from_result(r);
  f.solve_time_us = us;
  f.samples_total = static_cast<int>(samples_->size());
  f.noise_rot_deg = cfg_.noise_rot_deg;
  f.noise_mm = cfg_.noise_mm;
  const auto now = std::chrono::system_clock::now();
  f.date = format_iso8601_utc(now);
  // The validity the cell checks before cutting (residual limits): a result
  // that would be refused is not saved.
  if (auto v = check_validity(f, cfg_, now); !v) {
    fail(CalibFailure::OverLimits, "%s", v.error().c_str());
    return;
  }
  if (!keep_previous()) return;
  if (auto w = write_calib_json(file_, f); !w) {
    fail(CalibFailure::SaveFailed, "%s", w.error().what.c_str());
    return;
  }
  result_.valid_for_ns = static_cast<std::int64_t>(cfg_.max_age_days) * 86'400'000'000'000LL;
  result_.X = r.est.X;
  result_.Y = r.est.Y;
  result_.Z = r.est.Z;
  result_.samples_total = samples_->size();
  result_.samples_used = r.samples_used;
  result_.outliers = r.outliers.size();
  result_.rms_rot_deg = r.rms_rot_deg;
  result_.rms_mm = r.rms_trans_mm;
  result_.variance_factor = r.variance_factor;
  result_.solve_time_us = us;
}

// The calib.json about to be replaced becomes calib.json.previous (none yet:
// nothing to keep). A failure to keep it stops the save.
bool CalibrationWorker::keep_previous() {
  if (::access(file_.c_str(), F_OK) != 0) return true;
  std::string bytes;
  if (auto r = read_file_bytes(file_, bytes); !r) {
    fail(CalibFailure::SaveFailed, "%s", r.error().what.c_str());
    return false;
  }
  if (auto w = write_file_atomically(previous_calibration_file(file_), bytes); !w) {
    fail(CalibFailure::SaveFailed, "%s", w.error().what.c_str());
    return false;
  }
  return true;
}

void CalibrationWorker::rollback() {
  const std::string prev = previous_calibration_file(file_);
  std::string prev_bytes, cur_bytes;
  if (auto r = read_file_bytes(prev, prev_bytes); !r) {
    fail(CalibFailure::NoPrevious, "rollback: %s", r.error().what.c_str());
    return;
  }
  auto f = parse_calib_json(prev_bytes, prev);
  if (!f) {
    fail(CalibFailure::NoPrevious, "rollback: %s", f.error().what.c_str());
    return;
  }
  const auto now = std::chrono::system_clock::now();
  if (auto v = check_validity(*f, cfg_, now); !v) {
    fail(CalibFailure::PreviousInvalid, "rollback: %s: %s", prev.c_str(), v.error().c_str());
    return;
  }
  const bool have_current = static_cast<bool>(read_file_bytes(file_, cur_bytes));
  if (auto w = write_file_atomically(file_, prev_bytes); !w) {
    fail(CalibFailure::SaveFailed, "rollback: %s", w.error().what.c_str());
    return;
  }
  // The replaced calibration is kept in its turn (a second rollback undoes this one).
  if (have_current) (void)write_file_atomically(prev, cur_bytes);
  result_.X = f->X;
  result_.Y = f->Y;
  result_.Z = f->Z;
  result_.samples_total = static_cast<std::size_t>(f->samples_total);
  result_.samples_used = static_cast<std::size_t>(f->samples);
  result_.rms_rot_deg = f->rms_rot_deg;
  result_.rms_mm = f->rms_mm;
  result_.rolled_back = true;
  const auto date = parse_iso8601_utc(f->date);  // valid: check_validity read it
  const auto expires = *date + std::chrono::hours(24 * cfg_.max_age_days);
  result_.valid_for_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(expires - now).count();
}

}  // namespace ovicut::app
