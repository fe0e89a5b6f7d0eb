#pragma once
// The simulated 3D scanner: what a structured-light scanner at a pose sees
// of a carcass (docs/carcass-model.md).
//
// Pixel grid: one ray per pixel, angular step = sim.point_spacing_mm /
// scanner.working_distance_mm (so points are ~point_spacing apart at the
// working distance), fov_h x fov_v degrees, centred on the optical axis +z of
// {S} (x right, y down). A ray returns a point where it first hits the
// carcass if the hit is within [range_min_mm, range_max_mm] along the ray and
// the surface faces the scanner (incidence below sim.scanner_max_incidence_deg;
// occluded and back-facing surfaces give nothing). Then:
//   - noise: Gaussian along the ray, sigma sim.scanner_noise_mm;
//   - stray points: a fraction sim.stray_fraction of the returns is moved
//     toward the scanner by 5..150 mm (floating in front of the surface);
//   - holes: the grid is cut into 8 x 8 pixel patches and a fraction
//     sim.hole_fraction of the patches returns nothing.
// Every draw is keyed on (seed, pixel), so a seed gives the same cloud.
#include <cstddef>
#include <cstdint>
#include <string>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_model.hpp"

namespace ovicut::sim {

class ScannerModel {
 public:
  ScannerModel(const config::ScannerConfig& scanner, const config::SimConfig& sim);

  // Renders the carcass from T_O2_S ({O2} -> {S}) into out, in {S}, mm.
  // out is cleared first and never grows: when it is full the render stops
  // and the error says so (the points so far stay in out). Returns the
  // number of points written.
  Expected<std::size_t, std::string> render(const CarcassModel& carcass, const Pose& T_O2_S, std::uint64_t seed,
                                            cloud::PointCloud& out) const;

  [[nodiscard]] int columns() const { return cols_; }
  [[nodiscard]] int rows() const { return rows_; }
  // The unit ray of pixel (col, row) in {S}.
  [[nodiscard]] Vec3 ray(int col, int row) const;

 private:
  config::ScannerConfig scanner_;
  config::SimConfig sim_;
  int cols_ = 0, rows_ = 0;
  double step_ = 0;  // rad per pixel
  double cos_max_incidence_ = 0;
};

}  // namespace ovicut::sim
