#pragma once
// The simulated cell's calibration when none is given and the cell's own
// calibration mode is not asked for: samples of the true cell from the
// calibration generator, with the configured pose noise, solved by the
// robust method as `ovicut calibrate` would. Start-up only: throws when the
// generator or the solver fails.
#include <string>

#include "algo/base/pose.hpp"
#include "config/cell_config.hpp"

namespace ovicut::simulation {

struct SimCalibration {
  Pose X, Y;
  bool valid = false;  // the residuals within [calibration]'s limits
  std::string date;    // of the calib.json written ("" when none is)
};

// out_dir non-empty: writes out_dir/calib.json.
SimCalibration calibrate_simulated_cell(const config::CellConfig& cfg, const std::string& out_dir);

}  // namespace ovicut::simulation
