#pragma once
// The candidate scan poses of the pose design (docs/cell.md, "Scan pose
// design"): scanner positions on circles about the nominal centre line, at a
// few stand-offs, heights, azimuths, elevations and two image orientations,
// kept only where the scanning robot reaches them inside its joint limits
// and its wrist, flange and scanner stay clear of the keep-out volumes (the
// carcass envelope, the hook, the two clamps).
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/base/pose.hpp"
#include "config/cell_config.hpp"

namespace ovicut::sim {

// An axis-aligned box in {O2}, mm.
struct KeepOutBox {
  std::string name;
  Vec3 min, max;
};

// The volumes the scanning robot's wrist, flange and scanner keep out of,
// by clearance_mm. The cell's configuration has no fixture geometry, so
// these are the design's assumptions (docs/cell.md): the carcass envelope
// (centre line x 1300..1500, y -30..30, neck end 350..550, height up to
// 1450, forelegs spread to ~400 mm off the axis), the hook above it and
// the clamp jaws holding the forelegs on either side.
struct KeepOut {
  std::vector<KeepOutBox> boxes{
      {"carcass envelope", Vec3(1050, -450, 330), Vec3(1760, 450, 2010)},
      {"hook", Vec3(1250, -300, 2000), Vec3(1550, 300, 2700)},
      {"clamp low-y", Vec3(1200, -700, 330), Vec3(1760, -300, 1100)},
      {"clamp high-y", Vec3(1200, 300, 330), Vec3(1760, 700, 1100)},
  };
  double clearance_mm = 50;
};

struct CandidateGrid {
  Vec3 centre_O2{1400, 0, 0};  // nominal centre line (x, y)
  double back_mm = 100;        // nominal back surface from the centre line
  std::vector<double> standoff_mm{640, 720};
  std::vector<double> azimuth_deg{-60, -45, -30, -15, 0, 15, 30, 45, 60};
  std::vector<double> height_mm{450, 650, 850, 1050, 1250, 1450, 1550};
  std::vector<double> elevation_deg{-30, -15, 0, 15, 30, 45};  // optical axis above horizontal
  std::vector<double> roll_deg{0, 90};                         // 0: image y down; 90: image x down (portrait)
};

struct Candidate {
  Pose scanner_O2;        // T_O2_S
  config::ScanPose pose;  // flange A in {O1} (area and index set when chosen)
  Joints q{};             // the scanning robot's joints there (nearest to park)
  double height_mm = 0;   // the grid's height level
  std::string label;      // "z1250 az-15 el+15 d640 roll0"
};

struct CandidateCounts {
  int generated = 0, unreachable = 0, collides = 0;
};

// The scanner pose in {O2} at azimuth, height, elevation and roll (degrees)
// on the circle of radius back + standoff about the centre line.
Pose scanner_pose_on_circle(const CandidateGrid& g, double azimuth_deg, double height_mm, double elevation_deg,
                            double standoff_mm, double roll_deg);

// Where the pose collides: the first keep-out box the wrist-flange-scanner
// chain comes within clearance of ("" when clear).
std::string keep_out_violation(const KeepOut& k, const Vec3& wrist, const Vec3& flange, const Vec3& scanner);

// The reachable, collision-free candidates (frames: sim.true_X, true_Y).
std::vector<Candidate> make_candidates(const config::CellConfig& cfg, const CandidateGrid& g, const KeepOut& k,
                                       CandidateCounts& counts);

}  // namespace ovicut::sim
