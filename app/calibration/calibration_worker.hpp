#pragma once
// CalibrationWorker: solves AXB = YCZ for the cell's calibration mode off the
// control cycle's thread, checks the result against the validity limits and
// saves calib.json (spec cell.md, calibration.md; docs/calibration.md).
//
// The cycle hands it the samples with submit() (copied into a buffer reserved
// at construction, no allocation) and polls it; the solve (the configured
// method, `robust` or `paper`), the check (check_validity: residual limits)
// and the atomic write run on the worker's thread, which may allocate (the
// JSON text). A result that fails the solve or the check is not saved: the
// last good calib.json stays as it was. Errors are values: poll() says
// Failed and error() says why, in a fixed buffer.
//
// Rollback (`ovicut ctl CalibrationRollback`): every save first keeps the
// calib.json it replaces as calib.json.previous. submit_rollback() reads
// that file with the one reader, checks it with the same validity check
// (age, residual limits) and, when it passes, swaps the two files: the
// previous calibration is calib.json again and the one it replaces becomes
// calib.json.previous (a second rollback undoes the first). Refused: nothing
// changes on disk.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>

#include "algo/calib/types.hpp"
#include "config/cell_config.hpp"

namespace ovicut::app {

enum class CalibSolveState : std::uint8_t { Idle, Busy, Done, Failed };

// Why a calibration run failed (the detail of its alarm).
enum class CalibFailure : std::int32_t {
  None = 0,
  SolveFailed = 1,      // the solver refused the set (too few, degenerate, numerical)
  OverLimits = 2,       // rms residuals above the configured limits
  SaveFailed = 3,       // calib.json could not be written
  BadPoseList = 4,      // no pose pairs, more than the capacity, or fewer than the method needs
  SampleFailed = 5,     // a sample could not be taken (robot or scanner)
  NoPrevious = 6,       // rollback: no calib.json.previous, or it cannot be read
  PreviousInvalid = 7,  // rollback: the previous calibration fails the validity check
};

struct CalibRunResult {
  Pose X, Y, Z;
  std::size_t samples_total = 0, samples_used = 0, outliers = 0;
  double rms_rot_deg = 0, rms_mm = 0;
  double variance_factor = 0;
  std::int64_t solve_time_us = 0;
  std::int64_t valid_for_ns = 0;  // from now until its age limit (date + max_age_days)
  bool rolled_back = false;       // the result of a rollback, not of a solve
};

// Where a calibration file's predecessor is kept.
std::string previous_calibration_file(const std::string& file);

class CalibrationWorker {
 public:
  // `file`: where calib.json is saved. The thread starts at construction.
  CalibrationWorker(const config::CalibrationConfig& cfg, std::size_t capacity, std::string file);
  ~CalibrationWorker();
  CalibrationWorker(const CalibrationWorker&) = delete;
  CalibrationWorker& operator=(const CalibrationWorker&) = delete;

  // Starts one solve of a copy of `samples` (at most capacity()). False when busy or too many.
  bool submit(std::span<const calib::Sample> samples);
  // Starts a rollback to calib.json.previous (see above). False when busy.
  bool submit_rollback();
  [[nodiscard]] CalibSolveState poll() const { return static_cast<CalibSolveState>(state_.load()); }
  // After Done: the result (valid until the next submit).
  [[nodiscard]] const CalibRunResult& result() const { return result_; }
  // After Failed: why.
  [[nodiscard]] CalibFailure failure() const { return failure_; }
  [[nodiscard]] const char* error() const { return error_.data(); }
  // Back to Idle after Done or Failed.
  void acknowledge();
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  // Blocks until a running solve has finished (simulated-time harness only).
  void wait() const;

 private:
  void run();
  void solve();
  void rollback();
  bool keep_previous();
  void fail(CalibFailure f, const char* fmt, ...)
#if defined(__GNUC__)
      __attribute__((format(printf, 3, 4)))
#endif
      ;

  const config::CalibrationConfig& cfg_;
  std::size_t capacity_;
  std::string file_;
  std::unique_ptr<calib::SampleSet> samples_;  // reserved: the solvers' compile-time maximum
  std::unique_ptr<calib::CalibOutcome> outcome_;
  CalibRunResult result_{};
  CalibFailure failure_ = CalibFailure::None;
  std::array<char, 256> error_{};
  std::atomic<int> state_{0};  // CalibSolveState
  std::atomic<bool> job_{false}, quit_{false};
  bool rollback_job_ = false;  // written before job_, read after it
  mutable std::mutex mu_;
  mutable std::condition_variable cv_, done_cv_;
  std::thread thread_;
};

}  // namespace ovicut::app
