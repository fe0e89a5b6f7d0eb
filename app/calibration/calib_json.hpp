#pragma once
// calib.json (spec interfaces.md, "Calibration result"): writing it
// atomically, reading it back for `plan` and the cell, and the cell's
// validity check (spec calibration.md, "Validity").
//
// Keys written: method, X, Y, Z (4 x 4 row-major nested arrays, mm), samples
// (samples used), outliers (indices), residual_rms {rotation_deg,
// translation_mm}, std {X,Y,Z: {rotation_deg[3], translation_mm[3]}},
// solve_time_us, date (ISO-8601 UTC, "YYYY-MM-DDTHH:MM:SSZ"); added: samples_total,
// converged, iterations, gradient_norm (paper), variance_factor, noise_rot_deg,
// noise_mm, residuals [{rotation_deg, translation_mm, outlier}] per input sample.
// The reader requires X and Y (what `plan` needs) and reads the rest when
// present. It is the one reader of calib.json: `ovicut plan`, `ovicut run`,
// `ovicut sim` and the cell accept and refuse the same files. A pose's last
// row must be 0,0,0,1 within 1e-9 and its rotation orthonormal with
// determinant +1 within kCalibRotationTolerance (the tolerance of the sample
// files, interfaces.md: files printed with 4 to 6 decimals pass), and is
// re-orthonormalised to the nearest rotation. Numbers must be finite; counts
// whole. No exceptions. Errors: "FILE:LINE: not valid JSON (byte N)",
// "FILE:LINE: KEY: what" for a missing or wrong key (the line where the key
// first appears, 1 if it does not), "FILE: cannot read: reason".
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/calib/types.hpp"
#include "app/support/file_error.hpp"
#include "config/cell_config.hpp"

namespace ovicut::app {

inline constexpr double kCalibRotationTolerance = 1e-3;

struct CalibFile {
  std::string method = "robust";
  Pose X, Y, Z;
  int samples = 0;        // used (inliers)
  int samples_total = 0;  // in the sample file
  std::vector<int> outliers;
  double rms_rot_deg = 0, rms_mm = 0;
  bool has_rms = false;
  calib::PoseStd std_X, std_Y, std_Z;
  std::int64_t solve_time_us = 0;
  std::string date;  // ISO-8601 UTC
  std::optional<bool> converged;
  std::optional<int> iterations;
  std::optional<double> gradient_norm;
  double variance_factor = 0;
  double noise_rot_deg = 0, noise_mm = 0;  // the prior given to the solver
  // robust: the noise estimated from the data, with its standard deviations
  // (written as "noise_estimate"; not read back: informative).
  std::optional<calib::NoiseLevels> noise_estimate;
  struct Residual {
    double rot_deg = 0, mm = 0;
    bool outlier = false;
  };
  std::vector<Residual> residuals;
};

// From a solver result (the caller adds date, solve time and noise).
CalibFile calib_file_from_result(const calib::CalibResult& r);

std::string format_iso8601_utc(std::chrono::system_clock::time_point t);
// Parses "YYYY-MM-DDTHH:MM:SSZ" (fractional seconds allowed); nullopt if malformed.
std::optional<std::chrono::system_clock::time_point> parse_iso8601_utc(const std::string& s);

std::string calib_json_text(const CalibFile& c);
Expected<void, FileError> write_calib_json(const std::string& path, const CalibFile& c);
Expected<CalibFile, FileError> read_calib_json(const std::string& path);
Expected<CalibFile, FileError> parse_calib_json(const std::string& text, const std::string& name);

// The cell's check before cutting: refuses (with the reason, for
// CALIBRATION_INVALID) a result older than max_age_days, with a bad or
// missing date, or whose rms residuals exceed max_residual_rot_deg /
// max_residual_mm.
Expected<void, std::string> check_validity(const CalibFile& c, const config::CalibrationConfig& cfg,
                                           std::chrono::system_clock::time_point now_utc);

}  // namespace ovicut::app
