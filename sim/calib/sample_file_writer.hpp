#pragma once
// Writes a calibration sample file (spec interfaces.md): `#` comment lines,
// then one line per sample of 48 comma-separated numbers, A, B, C row-major
// 4 x 4, mm, printed with 17 significant digits (exact round trip).
#include <string>

#include "algo/calib/types.hpp"

namespace ovicut::sim {

// Returns an empty string on success, else the error ("PATH: what").
// `comment` may hold several lines; each is written with a leading "# ".
std::string write_sample_file(const std::string& path, calib::SampleSpan samples, const std::string& comment);

}  // namespace ovicut::sim
