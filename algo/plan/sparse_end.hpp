#pragma once
// A cut path's end continued over sparsely seen surface.
//
// The density filter (density_filter.hpp) keeps a voxel with enough
// neighbours; a flank the scanners see only at grazing angles has a few rays
// per cell, so most of its voxels fail that test although they lie on the
// surface, and the few kept there form pieces too short to be a part of
// their own: a path traced on the kept voxels alone stops short of the
// visible edge (by up to 40 mm on flat-sided carcasses). This continues a
// path end through the slab's points, kept or removed, while they carry on
// the contour: each step goes to the farthest point at most step_mm ahead of
// the end and within 45 deg of the current direction. A stray floating off
// the surface is alone and seldom lies just ahead of an end in that cone; a
// strip of grazing scan points does.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::plan {

struct SparseEndParams {
  double z0 = 0;               // the cut plane
  double near_plane_mm = 1.5;  // only points this near it are followed (half the slab)
  double step_mm = 12.0;       // farthest step between two points of the strip (3 node cells)
  double max_mm = 80.0;        // longest continuation of one end
  double cover_mm = 6.0;       // a point this near another piece's path is that piece's (1.5 node cells)
};

inline constexpr std::size_t kMaxSparseSteps = 24;

// Continues the path `rs` (2-D, in the plane) at its front (at_front) or
// back through `slab` and `sparse` (the slab's removed voxels; nothing is
// done without them); it stops before a point within cover_mm of `covered`
// (surface another piece of the path follows). The points added are
// inserted at that end, so rs must have the capacity (at most
// kMaxSparseSteps more). Returns the number of points added.
std::size_t continue_over_sparse(std::span<const cloud::Point> slab, std::span<const cloud::Point> sparse,
                                 std::span<const Eigen::Vector2d> covered, std::vector<Eigen::Vector2d>& rs,
                                 bool at_front, const SparseEndParams& prm);

}  // namespace ovicut::plan
