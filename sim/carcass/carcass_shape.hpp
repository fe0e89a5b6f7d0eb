#pragma once
// The carcass's solid primitives, in the carcass frame {C} (origin on the
// body's axis at the neck end, x toward the back, z up): a lofted body and
// round cones for the limbs. Each primitive answers three questions: the
// first entry of a ray (for rendering), a signed distance (for the tests'
// "points lie on the surface"), and its outward normal at a hit.
// The carcass is the union of the primitives, so the union's first hit is
// the nearest of the primitives' first hits (no blending between them).
#include <array>
#include <cstddef>
#include <vector>

#include "algo/base/pose.hpp"

namespace ovicut::sim::shape {

// One height of the body's profile: the section there is two half
// superellipses |u|^e + |v|^e = 1 sharing the y semi-axis: x >= spine_x_mm
// (the back) with semi-axis back_mm, x < spine_x_mm (the opened belly) with
// belly_mm, |y| up to half_width_mm. e = 2 (ellipses) is the first shape
// family; the second sweeps squarer sections (e up to ~3.5) along a spine
// that arches toward the back (spine_x_mm). The exponent is one per body.
struct Section {
  double half_width_mm = 0, back_mm = 0, belly_mm = 0;
  double spine_x_mm = 0;
};

// The body: sections interpolated (monotone cubic) between knots, tabulated
// every 1 mm of height; flat ends at z = 0 (the cut end of the neck) and at
// z = top (hidden between the hind legs).
class Loft {
 public:
  Loft() = default;
  // knots: z (mm, increasing, first 0) and the section there; exponent >= 2.
  Loft(const std::vector<double>& z, const std::vector<Section>& sections, double exponent = 2.0);

  [[nodiscard]] double top() const { return top_; }
  [[nodiscard]] Section section(double z) const;  // z clamped to [0, top]
  // A lower bound of the distance to the solid (negative inside); cheap.
  [[nodiscard]] double bound(const Vec3& p, double* g_out = nullptr) const;
  // Signed distance to the surface (negative inside), within ~0.01 mm.
  [[nodiscard]] double signed_distance(const Vec3& p) const;
  // First entry of the ray o + t d (|d| = 1) with t in [t_min, t_max].
  bool intersect(const Vec3& o, const Vec3& d, double t_min, double t_max, double& t, Vec3& n) const;
  [[nodiscard]] Vec3 normal(const Vec3& p) const;  // outward, unit
  [[nodiscard]] const Vec3& box_min() const { return box_min_; }
  [[nodiscard]] const Vec3& box_max() const { return box_max_; }

 private:
  struct Row {
    double w, b, f, dw, db, df, x0, dx0;
  };
  // |(u, v)|_e and its gradient (for e = 2 the Euclidean norm).
  [[nodiscard]] double norm_e(double u, double v) const;
  [[nodiscard]] Row row(double z) const;
  [[nodiscard]] double section_distance(double x, double y, double z) const;  // signed, in-plane
  std::vector<Row> table_;                                                    // every 1 mm from 0 to top
  double top_ = 0;
  double slope_ = 0;  // largest |d(semi-axis)/dz| (and of the spine's x)
  double e_ = 2.0;
  Vec3 box_min_ = Vec3::Zero(), box_max_ = Vec3::Zero();
};

// A round cone: the convex hull of two spheres (centre a radius ra, centre b
// radius rb), optionally cut flat by the plane z = z_cut (keeping z <= z_cut),
// which gives a hind leg its cut end.
class RoundCone {
 public:
  RoundCone() = default;
  RoundCone(const Vec3& a, double ra, const Vec3& b, double rb, double z_cut = 1e30);
  // Exact signed distance of the round cone; with the cut, a lower bound
  // (exact except near the rim of the cut face). Negative inside.
  [[nodiscard]] double signed_distance(const Vec3& p) const;
  bool intersect(const Vec3& o, const Vec3& d, double t_min, double t_max, double& t, Vec3& n) const;
  [[nodiscard]] Vec3 normal(const Vec3& p) const;
  [[nodiscard]] const Vec3& box_min() const { return box_min_; }
  [[nodiscard]] const Vec3& box_max() const { return box_max_; }

 private:
  [[nodiscard]] double cone_distance(const Vec3& p) const;
  Vec3 a_ = Vec3::Zero(), b_ = Vec3::Zero();
  double ra_ = 0, rb_ = 0, z_cut_ = 1e30;
  Vec3 box_min_ = Vec3::Zero(), box_max_ = Vec3::Zero();
};

// Ray against an axis-aligned box: the parameter interval inside it, clipped
// to [t0, t1]; false if empty.
bool clip_to_box(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t0, double& t1);

}  // namespace ovicut::sim::shape
