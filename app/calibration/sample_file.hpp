#pragma once
// Reading a calibration sample file (spec interfaces.md, "Calibration
// samples"). Start-up / command-line code: it allocates and reads a file.
//
// Refusals (error text, one line): `FILE:N: what`, N the 1-based file line:
//   - not 48 comma-separated fields, a field that is not a number, NaN or inf;
//   - a matrix whose last row is not 0,0,0,1 (to 1e-9);
//   - a rotation not orthonormal (max |R^T R - I| > 1e-3) or whose determinant
//     is not +1 within 1e-3; within those limits it is re-orthonormalised (SVD);
//   - more samples than `max_samples` (at the first line too many);
//   - fewer samples than `min_samples` (N = the file's last line);
//   - a file that cannot be read: `FILE: cannot read: reason`.
#include <cstddef>
#include <string>

#include "algo/base/expected.hpp"
#include "algo/calib/types.hpp"

namespace ovicut::app {

inline constexpr double kSampleOrthoTol = 1e-3;

// `what` names the need in the too-few message, e.g. "method robust".
Expected<void, std::string> read_sample_file(const std::string& path, std::size_t min_samples, std::size_t max_samples,
                                             const std::string& what, calib::SampleSet& out);

// The same on text already in memory; `name` is used as FILE in messages.
Expected<void, std::string> parse_sample_text(const std::string& text, const std::string& name, std::size_t min_samples,
                                              std::size_t max_samples, const std::string& what, calib::SampleSet& out);

}  // namespace ovicut::app
