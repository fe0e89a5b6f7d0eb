#pragma once
// `plan` needs only X ({E1}->{S}) and Y ({O1}->{O2}) from calib.json
// (interfaces.md) and ignores every other key. Each is a 4x4 row-major
// homogeneous matrix, last row 0 0 0 1, rotation orthonormal with
// determinant +1 to within 1e-3 (re-orthonormalised). Refused as
// "FILE:LINE: what" (JSON syntax, missing key, wrong shape, bad rotation).
#include <string>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "app/core/scan_files/scan_file.hpp"

namespace ovicut::app {

struct CalibXY {
  Pose X, Y;
};

Expected<CalibXY, FileError> read_calib_xy(const std::string& path);
Expected<CalibXY, FileError> parse_calib_xy(const std::string& text, const std::string& name);

}  // namespace ovicut::app
