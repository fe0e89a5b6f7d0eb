#pragma once
// A hanging sheep carcass for the simulator (docs/carcass-model.md): its
// shape, its true landmarks and cut heights (spec cutting-scheme.md), ray
// casting for the scanner model and the distance to its surface for tests.
//
// Frames: {O2} (cutting robot base, z up, mm) for everything public. The
// parameters of the limbs are in the carcass frame {C}: origin on the body's
// axis at the neck end (centre_x, centre_y, z_neck), x toward the back (the
// scanning robot) turned by yaw about z, z up.
//
// The shape is a union of solids: a lofted body (elliptic half-sections,
// rounder at the back, flatter toward the opened belly, widest at the
// rack/loin, narrowing to the neck, flat cut end at the bottom), two hind
// legs (round cones from the rump up to the hook, cut flat at the top, in a V
// so a slab above the crotch crosses two parts) and two forelegs (round cones
// from the shoulders, spread outward 0..45 deg below horizontal, tips above
// the neck end). No allocation after construction; all queries are const and
// thread-safe.
#include <array>
#include <cstdint>
#include <vector>

#include "algo/base/pose.hpp"
#include "config/cell_config.hpp"
#include "sim/carcass/carcass_shape.hpp"

namespace ovicut::sim {

// One height of the body: z as a fraction of the height (0 = neck end),
// half-width (y), back (x >= 0) and belly (x < 0) semi-axes, mm.
struct BodyKnot {
  double z_frac = 0, half_width_mm = 0, back_mm = 0, belly_mm = 0;
  double spine_x_mm = 0;  // the section's centre off the axis toward the back (family 2's arched spine)
};

// A limb in {C}: a round cone from root (inside the body) to end, radii at
// both; z_cut (hind legs only) cuts it flat at that height.
struct LimbParams {
  Vec3 root = Vec3::Zero(), end = Vec3::Zero();
  double root_radius_mm = 0, end_radius_mm = 0;
  double z_cut_mm = 1e30;  // {C} z of the flat cut end; 1e30 = none (forelegs)
};

struct CarcassParams {
  // placement in {O2}
  double centre_x_mm = 1400, centre_y_mm = 0;  // the body's axis
  double yaw_deg = 0;                          // about +z; 0 = back toward +x of {O2}
  double z_neck_mm = 450;                      // the neck's cut end (lowest point)
  double height_mm = 1150;                     // z_hindleg - z_neck (the higher hind leg)
  // body: knots from the neck end (z_frac 0) to the crotch (last knot)
  std::vector<BodyKnot> body;
  // 1: lofted ellipses, straight round-cone limbs, flat neck end and rump;
  // 2: swept superellipses (body_exponent) along an arched spine, jointed
  // limbs of tapered capsules (upper_limbs: thigh and upper arm), a
  // rounded neck and a domed rump.
  int family = 1;
  double body_exponent = 2.0;
  // [0] low-y, [1] high-y ({C} y < 0 and > 0); for family 2 the distal
  // segments (shank, forearm with the tip)
  std::array<LimbParams, 2> hind_legs, forelegs;
  std::vector<LimbParams> upper_limbs;  // family 2: proximal segments, joined to the distal ones
  // descriptive values the limbs were built from (not read back)
  std::array<double, 2> foreleg_below_horizontal_deg{0, 0};
  std::array<double, 2> foreleg_toward_back_deg{0, 0};
};

struct CarcassTruth {
  double z_neck = 0, z_foreleg = 0, z_hindleg = 0;              // landmarks (cutting-scheme.md), {O2} z
  Vec3 centre = Vec3::Zero();                                   // on the centre line; z at mid height
  std::array<Vec3, 2> foreleg_tip{Vec3::Zero(), Vec3::Zero()};  // [0] low-y, [1] high-y
  double body_width_cut4 = 0;                                   // y-extent of the surface at cut 4 (ratio 0.5)
};

class CarcassModel {
 public:
  // A carcass varied within the envelope (CELL_GEOMETRY, cutting-scheme.md):
  // height 850..1450, body width at cut 4 about 230..480, centre line
  // x 1300..1500, y -30..30, neck end z 350..550, yaw -10..10 deg.
  static CarcassModel random(std::uint64_t seed);
  static CarcassModel nominal();  // mid-envelope, yaw 0
  // The second, independent shape family (see CarcassParams::family) over
  // the same envelope, with a wider variation (docs/planning.md): foreleg slope
  // 5..40 deg, foreleg length 230..330 mm, tip radius 20..25 mm, yaw +-6 deg.
  static CarcassModel random_family2(std::uint64_t seed);
  explicit CarcassModel(const CarcassParams& p);

  [[nodiscard]] const CarcassParams& params() const { return params_; }
  [[nodiscard]] const CarcassTruth& truth() const { return truth_; }
  // {O2} -> {C}: the carcass frame.
  [[nodiscard]] const Pose& frame() const { return frame_; }

  // The true cut heights: [0] cut 1, [1..5] cuts 3..7 (z in {O2}).
  [[nodiscard]] std::array<double, 6> cut_heights(const config::CuttingConfig& c) const;

  // Unsigned distance to the true surface, mm (exact outside the solid;
  // inside, the depth below the surface of the deepest part containing it).
  [[nodiscard]] double distance_to_surface(const Vec3& p_O2) const;
  // Signed: negative inside the carcass.
  [[nodiscard]] double signed_distance(const Vec3& p_O2) const;
  // The outward unit normal of the surface at a point on (or within a
  // millimetre of) it: the normal of the primitive whose surface is nearest.
  [[nodiscard]] Vec3 surface_normal(const Vec3& p_O2) const;
  // Inside the solid (cheap; no distance computed).
  [[nodiscard]] bool contains(const Vec3& p_O2) const;
  // First hit of the ray origin + t dir (dir unit, t > 0) with the surface;
  // t in mm along dir, normal outward, unit, {O2}. False if it misses.
  bool intersect(const Vec3& origin, const Vec3& dir, double& t, Vec3& normal) const;

 private:
  void compute_truth();
  CarcassParams params_;
  Pose frame_;  // {O2} -> {C}
  shape::Loft body_;
  std::vector<shape::RoundCone> limbs_;  // hind 0, hind 1, fore 0, fore 1, then the upper limbs
  CarcassTruth truth_;
};

}  // namespace ovicut::sim
