#include "app/simulation/sim_calibration.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>

#include "algo/calib/robust.hpp"
#include "app/calibration/calib_json.hpp"
#include "sim/calib/calib_samples.hpp"

namespace ovicut::simulation {

SimCalibration calibrate_simulated_cell(const config::CellConfig& cfg, const std::string& out_dir) {
  sim::CalibSimOptions co;
  co.samples = static_cast<std::size_t>(cfg.sim.calibration_samples);
  co.noise_rot_deg = cfg.calibration.noise_rot_deg;
  co.noise_mm = cfg.calibration.noise_mm;
  co.seed = cfg.sim.seed + 17;
  co.scan_robot = cfg.scan_robot.opw;
  co.cut_robot = cfg.cut_robot.opw;
  co.scan_limits = cfg.scan_robot.limits;
  co.cut_limits = cfg.cut_robot.limits;
  calib::Estimate truth{cfg.sim.true_X, cfg.sim.true_Y, cfg.sim.true_Z};
  auto set = std::make_unique<sim::CalibSimSet>();
  if (!sim::generate_calib_samples(truth, co, *set)) throw std::runtime_error("calibration sample generator failed");
  calib::RobustOptions ro;
  ro.noise.rot_rad = deg2rad(std::max(cfg.calibration.noise_rot_deg, 1e-4));
  ro.noise.trans_mm = std::max(cfg.calibration.noise_mm, 1e-3);
  auto out = calib::solve_robust(set->measured.span(), ro);
  if (!out) throw std::runtime_error("simulated calibration failed");
  SimCalibration c;
  c.X = out->est.X;
  c.Y = out->est.Y;
  c.valid =
      out->rms_rot_deg <= cfg.calibration.max_residual_rot_deg && out->rms_trans_mm <= cfg.calibration.max_residual_mm;
  if (!out_dir.empty()) {
    app::CalibFile f = app::calib_file_from_result(*out);
    f.date = app::format_iso8601_utc(std::chrono::system_clock::now());
    c.date = f.date;
    f.samples_total = static_cast<int>(set->measured.size());
    (void)app::write_calib_json(out_dir + "/calib.json", f);
  }
  return c;
}

}  // namespace ovicut::simulation
