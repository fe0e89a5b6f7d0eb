#pragma once
// An SVG chart of a calibration's per-sample residuals: two bar charts
// (rotation in degrees, translation in mm), one bar per sample in file order,
// outliers drawn red and marked, the rms of the inliers as a dashed line.
#include <string>

#include "app/calibration/calib_json.hpp"

namespace ovicut::app {

std::string residual_svg(const CalibFile& c, const std::string& title);

}  // namespace ovicut::app
