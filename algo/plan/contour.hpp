#pragma once
// A horizontal cut's path: the carcass surface where it meets the plane
// z = z0, followed along the contour (cutting-scheme.md "The seven cuts").
//
// 1. The slab points (|z - z0| <= slab_mm) are binned into 2-D cells of
//    node_mm; each occupied cell becomes a node at the mean (x, y) of its
//    points. This thins the slab's thickness to one node per cell.
// 1b. Where the surface is sloped (the top of the trunk, the crotch), the
//    slab's points of a cell lie up to slab_mm above or below the plane, and
//    so does their mean: each node is moved along the steepest direction of
//    the plane fitted to the points of its cell and its neighbours to where
//    that plane meets z = z0 (by at most slab_mm along it), so the path lies
//    on the surface and not on the slab's mean. Vertical walls are left as
//    they are (the move is zero there).
// 2. Nodes closer than part_gap_mm are linked. Connected components are the
//    separate parts (the two hind legs at cut 7); only a gap longer than
//    part_gap_mm separates parts.
// 3. In each part the path is the shortest chain between its two ends, with
//    links weighted by their squared length, so the chain takes the small
//    steps along the contour rather than chords across a curl: the ends are
//    found by two farthest-node searches (the graph's diameter). This follows
//    a flank that curls back (y not monotonic) and needs no star shape.
// 3b. Surface of the part that the chain passes by, farther than 1.5 cells
//    from it (the visible wall of a groove between the hind legs, the root
//    of a limb), is followed as an excursion: from the chain node nearest
//    to it out along it to its far end, then on along the chain (usually
//    across a gap, step 3's split, where the groove's other wall is not
//    seen). So the path does not bridge visible surface the plane crosses.
//    A link in the chain longer than 3 cells is a gap in the surface (the
//    crotch between the hind legs, say): the chain is split there into
//    pieces, each its own part, so no waypoint is placed in the gap.
//    Every part and piece is kept however short, one of a single node (one
//    cell) as a single waypoint: a cut is never shortened silently, and
//    the short parts measured were surface the plane crosses, within 0.1 mm
//    of the true surface (docs/planning.md); strays are the outlier
//    filter's to remove. Only a short piece that a longer part's path
//    covers after step 4b is dropped: it would be cut twice.
// 4. The chain is smoothed (3-node moving average, ends kept) and oriented
//    from its low-y end to its high-y end (or the reverse, start_low_y =
//    false); parts are covered in turn, the low-y part first.
// 4b. Each end is then continued over the slab's sparse points, the voxels
//    the density filter removed, while they carry on the contour
//    (sparse_end.hpp): a flank seen only at grazing angles.
// 5. Each part is resampled by arc length every spacing_mm, both ends kept.
//
// The output points lie in the plane (z = z0). inward[i] is the unit
// horizontal normal of the path, pointing into the carcass (chosen per part
// so that the outward normal faces `facing`, the direction toward the
// scanners, on average: a part the scanners saw faces them).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/sparse_end.hpp"

namespace ovicut::plan {

struct ContourParams {
  double z0 = 0;
  double spacing_mm = 10;
  double part_gap_mm = 25;
  double node_mm = 4;
  bool start_low_y = true;
  Eigen::Vector2d facing = Eigen::Vector2d::UnitX();
  SparseEndParams sparse_end;
};

struct ContourPoint {
  Eigen::Vector3d p;
  Eigen::Vector2d inward;
  int part;
};

enum class ContourStatus { Ok, NoPath, Full };

class ContourTracer {
 public:
  // Reserves for up to max_slab_points slab points, max_nodes nodes and
  // max_out path points.
  void reserve(std::size_t max_slab_points, std::size_t max_nodes, std::size_t max_out);
  // Traces the path through `slab` (points already selected by the slab test)
  // into out (cleared; at most out.capacity() points, else Full). `sparse`:
  // the slab's points the outlier filter removed, used only to continue the
  // ends (step 4b).
  ContourStatus trace(std::span<const cloud::Point> slab, const ContourParams& prm, std::vector<ContourPoint>& out,
                      int& parts, std::span<const cloud::Point> sparse = {});

 private:
  struct Node {
    Eigen::Vector2d xy;
    int comp;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();                           // sum of the points (relative to origin_)
    Eigen::Matrix<double, 6, 1> ss = Eigen::Matrix<double, 6, 1>::Zero();  // their second moments
    double n = 0;
    bool on_plane = true;  // its surface meets z = z0 (onto_plane): what a branch may follow
  };
  // Moves each node's (x, y) to where its surface meets the plane z = z0
  // (step 1b in the file comment).
  void onto_plane(double z0, double node_mm);
  static void extend_end(std::span<const cloud::Point> slab, Eigen::Vector2d& end, const Eigen::Vector2d& inner,
                         double node_mm);
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  struct Key {
    std::uint64_t key;  // cell_key.hpp
    std::uint32_t idx;
  };
  void dijkstra(std::size_t src, const std::vector<std::uint32_t>& members, double gap2);
  // Step 3b (contour_branches.cpp): surface of the part that the chain
  // passes by (a groove's wall, a limb's root) followed as an excursion.
  void follow_branches(double node_mm);
  std::vector<Key> keys_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> members_, chain_, stack_;
  std::vector<std::uint32_t> branch_, merged_;  // follow_branches' scratch
  std::vector<char> handled_, long_piece_;      // per chain index: in a piece of a part's length
  std::vector<Eigen::Vector2d> covered_xy_;     // other long pieces' nodes (the continuation stops there)
  std::vector<double> cost_, len_;
  std::vector<std::uint32_t> prev_;
  std::vector<char> done_;
  std::vector<Eigen::Vector2d> poly_;
  struct Part {
    std::size_t first, count;  // range in out
    double y_start;
    bool short_piece;  // shorter than a part's length: not continued
  };
  void drop_covered_short_pieces(double node_mm);
  std::vector<Part> part_list_;
  std::vector<ContourPoint> tmp_;
  std::vector<Eigen::Vector2d> sampled_;
};

}  // namespace ovicut::plan
