#pragma once
// The cell's scan poses (docs/carcass-model.md, "Scan poses"): 5 areas top to
// bottom x 5 scans across y, as commanded flange poses A_i in {O1}.
//
// Each scanner position lies on a circle about the nominal centre line
// (x = 1400, y = 0 in {O2}) at radius back + working distance, at azimuths
// -40, -20, 0, 20, 40 deg about +x of {O2} (the outer scans see the flanks
// past their widest point), looking at the centre line. The five areas split
// the envelope's height (neck end 350 .. hind legs 2050, {O2} z) into equal
// bands; each scanner looks at the middle of its band from no higher than
// max_scanner_z_mm (the IRB 1600 reaches no higher with the scanner level),
// pitched up for the top band, with image y (down) kept in the vertical
// plane. A_i = Y * T_O2_S * inverse(X), using the frames given.
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "config/cell_config.hpp"

namespace ovicut::sim {

struct ScanDesign {
  Vec3 centre_O2{1400, 0, 0};               // nominal centre line (x, y)
  double back_mm = 100;                     // nominal back surface from the centre line
  double z_low_mm = 330, z_high_mm = 2070;  // band covered, {O2} z
  double max_scanner_z_mm = 1550;           // highest scanner position
  int areas = 5;
  std::vector<double> azimuth_deg{-40, -20, 0, 20, 40};  // index 1..5: low-y to high-y
};

// Frames: sim.true_X and sim.true_Y are used as the geometry; in a real cell
// pass nominal ones. Poses are ordered area 1 (top) index 1..5, area 2, ...
std::vector<config::ScanPose> design_scan_poses(const config::SimConfig& sim, const config::ScannerConfig& scanner,
                                                const ScanDesign& design = {});

// Every pose reachable by the scanning robot (its OPW parameters and joint
// limits; the IRB 1600-10/1.45 defaults where robot.model is empty): the
// first unreachable one named in the error.
Expected<void, std::string> check_scan_poses_reachable(const std::vector<config::ScanPose>& poses,
                                                       const config::RobotModelConfig& robot);

// The proposed true frames of the simulated cell (CELL_GEOMETRY: nominal
// plus small errors): X {E1}->{S}, Y {O1}->{O2}, Z {E2}->{T}.
struct SimFrames {
  Pose X, Y, Z;
};
SimFrames proposed_sim_frames();

// R = Rz(yaw) Ry(pitch) Rx(roll), degrees (the configuration's rpy_deg).
Mat3 rotation_from_rpy_deg(double roll, double pitch, double yaw);
Vec3 rpy_deg_from_rotation(const Mat3& R);

// The TOML text of the poses (`[[scan.poses]]` tables) and of a pose as an
// inline table `{ position_mm = [...], rpy_deg = [...] }`.
std::string scan_poses_toml(const std::vector<config::ScanPose>& poses);
std::string pose_toml(const Pose& p);

// A cell configuration for the simulator's tests: the defaults, the scanning
// robot's model, the proposed frames and the designed scan poses.
config::CellConfig sim_test_config();

}  // namespace ovicut::sim
