#pragma once
// Simulated calibration sample sets with known X, Y, Z (spec calibration.md,
// docs/calibration.md): the cutting robot presents the target {T} near
// x ~ 1400 mm of {O2} facing +x, tilted and rolled at random; the scanning
// robot looks at it from 400..900 mm (the scanner's range) within a cone
// around the target's normal. Both flange poses are checked for reach by the
// arms' inverse kinematics inside their joint limits. Noise is the model of
// spec interfaces.md on A, B and C alike; gross outliers misread the target
// (B) by 5-15 deg and 30-80 mm. Deterministic for a seed.
#include <array>
#include <cstdint>

#include "algo/calib/types.hpp"
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::sim {

struct CalibSimOptions {
  std::size_t samples = 30;
  double noise_rot_deg = 0.0;     // per axis, every measured pose
  double noise_mm = 0.0;          // per axis
  double outlier_fraction = 0.0;  // of the samples, rounded
  double outlier_rot_min_deg = 5, outlier_rot_max_deg = 15;
  double outlier_mm_min = 30, outlier_mm_max = 80;
  double range_min_mm = 450, range_max_mm = 850;  // inside the scanner's 400..900
  double view_cone_deg = 30;                      // scanner direction around the target normal
  double target_tilt_deg = 30;                    // target normal around +x of {O2}
  std::uint64_t seed = 1;
  // The arms (defaults: spec robots.md).
  OpwParameters scan_robot, cut_robot;
  JointLimits scan_limits, cut_limits;
  CalibSimOptions();
};

struct CalibSimSet {
  calib::Estimate truth;
  calib::SampleSet measured;  // with noise and outliers
  calib::SampleSet exact;     // noise-free, consistent with truth
  std::array<bool, calib::kMaxSamples> outlier{};
  std::size_t outlier_count = 0;
};

// The nominal cell of CELL_GEOMETRY (X 120 mm along +z, Y = Rz(180) at
// (2700, 0, 0), Z 150 mm along +z), perturbed at random by up to
// perturb_deg and perturb_mm per axis when they are > 0.
calib::Estimate random_cell(std::uint64_t seed, double perturb_deg, double perturb_mm);

// Fills out (about 300 kB: keep it off small stacks). False if the poses
// could not be generated (samples > kMaxSamples, or too few reachable
// poses found within a bounded number of attempts).
bool generate_calib_samples(const calib::Estimate& truth, const CalibSimOptions& opt, CalibSimSet& out);

}  // namespace ovicut::sim
