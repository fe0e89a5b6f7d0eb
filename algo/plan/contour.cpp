#include "algo/plan/contour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "algo/plan/cell_key.hpp"
#include "algo/plan/resample.hpp"

namespace ovicut::plan {
namespace {
// A piece shorter than this is not continued over sparse points, and is
// dropped where a longer part's path covers it (drop_covered_short_pieces).
constexpr double kShortPieceMm = 30.0;
// A node whose own points' mean height is this near z0 is on the plane.
constexpr double kOnPlaneMm = 1.0;
}  // namespace

void ContourTracer::reserve(std::size_t max_slab_points, std::size_t max_nodes, std::size_t max_out) {
  tmp_.reserve(max_out);
  sampled_.reserve(max_out);
  keys_.reserve(max_slab_points);
  nodes_.reserve(max_nodes);
  members_.reserve(max_nodes);
  chain_.reserve(max_nodes);
  stack_.reserve(max_nodes);
  cost_.resize(max_nodes);
  len_.resize(max_nodes);
  prev_.resize(max_nodes);
  done_.resize(max_nodes);
  poly_.reserve(max_nodes);
  branch_.reserve(max_nodes);
  merged_.reserve(max_nodes);
  handled_.resize(max_nodes);
  long_piece_.resize(max_nodes);
  covered_xy_.reserve(max_nodes);
  part_list_.reserve(max_nodes);
}

// Dijkstra over `members` from src, link cost = squared length (links only
// below the gap); len_ = Euclidean length along the chosen chain.
void ContourTracer::dijkstra(std::size_t src, const std::vector<std::uint32_t>& members, double gap2) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (std::uint32_t m : members) {
    cost_[m] = inf;
    len_[m] = 0;
    prev_[m] = std::numeric_limits<std::uint32_t>::max();
    done_[m] = 0;
  }
  cost_[src] = 0;
  for (std::size_t it = 0; it < members.size(); ++it) {
    std::uint32_t u = std::numeric_limits<std::uint32_t>::max();
    double best = inf;
    for (std::uint32_t m : members)
      if (!done_[m] && cost_[m] < best) best = cost_[m], u = m;
    if (u == std::numeric_limits<std::uint32_t>::max()) break;
    done_[u] = 1;
    for (std::uint32_t v : members) {
      if (done_[v]) continue;
      const double d2 = (nodes_[v].xy - nodes_[u].xy).squaredNorm();
      if (d2 > gap2) continue;
      if (cost_[u] + d2 < cost_[v]) {
        cost_[v] = cost_[u] + d2;
        len_[v] = len_[u] + std::sqrt(d2);
        prev_[v] = u;
      }
    }
  }
}

// end: the chain's end point; inner: a point two nodes in. Moves end out
// along (end - inner) to the farthest slab point within 1.5 cells of it.
void ContourTracer::extend_end(std::span<const cloud::Point> slab, Eigen::Vector2d& end, const Eigen::Vector2d& inner,
                               double node_mm) {
  Eigen::Vector2d t = end - inner;
  if (t.norm() < 1e-9) return;
  t.normalize();
  const double r2 = 2.25 * node_mm * node_mm;
  double far = 0;
  Eigen::Vector2d side = Eigen::Vector2d::Zero();
  double nside = 0;
  for (const auto& p : slab) {
    const Eigen::Vector2d d = p.head<2>().cast<double>() - end;
    if (d.squaredNorm() > r2) continue;
    far = std::max(far, d.dot(t));
    side += d - d.dot(t) * t;
    nside += 1;
  }
  if (far > 0) end += far * t + (nside > 0 ? Eigen::Vector2d(side / nside) : Eigen::Vector2d::Zero());
}

void ContourTracer::onto_plane(double z0, double node_mm) {
  constexpr double kMinHorizontalNormal = 0.2;  // a surface within ~12 deg of horizontal: no steepest direction
  const double r2 = 2.25 * node_mm * node_mm;   // the cell and its 8 neighbours
  const double max_move = 2.0 * node_mm;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 6, 1> ss = Eigen::Matrix<double, 6, 1>::Zero();
    double n = 0;
    for (const Node& o : nodes_)
      if ((o.xy - nodes_[i].xy).squaredNorm() <= r2) s += o.s, ss += o.ss, n += o.n;
    cost_[i] = 0;  // scratch (cost_, len_): the move in x and y, applied below
    len_[i] = 0;
    // On the plane: its own points straddle z0, or the fitted surface meets
    // z0 within the allowed move (set below).
    const double own_dz = z0 - (nodes_[i].s.z() / nodes_[i].n + origin_.z());
    nodes_[i].on_plane = std::abs(own_dz) <= kOnPlaneMm;
    if (n < 6) continue;
    const Eigen::Vector3d m = s / n;
    Eigen::Matrix3d C;
    C << ss(0) / n - m.x() * m.x(), ss(1) / n - m.x() * m.y(), ss(2) / n - m.x() * m.z(), 0, ss(3) / n - m.y() * m.y(),
        ss(4) / n - m.y() * m.z(), 0, 0, ss(5) / n - m.z() * m.z();
    C(1, 0) = C(0, 1);
    C(2, 0) = C(0, 2);
    C(2, 1) = C(1, 2);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(C);
    const Eigen::Vector3d nrm = es.eigenvectors().col(0);
    const double nh = nrm.head<2>().norm();
    if (nh < kMinHorizontalNormal || !nrm.allFinite()) continue;
    // own mean height; move in the tangent plane until z = z0
    const double dz = z0 - (nodes_[i].s.z() / nodes_[i].n + origin_.z());
    const double a_free = -dz * nrm.z() / nh;
    const double a = std::clamp(a_free, -max_move, max_move);
    if (std::abs(a_free) <= max_move) nodes_[i].on_plane = true;
    cost_[i] = a * nrm.x() / nh;
    len_[i] = a * nrm.y() / nh;
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) nodes_[i].xy += Eigen::Vector2d(cost_[i], len_[i]);
}

// A short piece every point of which lies within 1.5 cells of a longer
// part's path is surface that path already covers (its end continued over
// it): dropped, not cut twice. Any other piece stays a part of its own.
void ContourTracer::drop_covered_short_pieces(double node_mm) {
  const double r2 = 2.25 * node_mm * node_mm;
  auto covered = [&](const Eigen::Vector3d& q) {
    for (const Part& o : part_list_) {
      if (o.short_piece) continue;
      for (std::size_t i = o.first; i < o.first + o.count; ++i) {
        const Eigen::Vector2d a = tmp_[i].p.head<2>(), d = q.head<2>() - a;
        if (d.squaredNorm() <= r2) return true;
        if (i + 1 == o.first + o.count) continue;
        const Eigen::Vector2d e = tmp_[i + 1].p.head<2>() - a;
        const double u = std::clamp(d.dot(e) / std::max(e.squaredNorm(), 1e-12), 0.0, 1.0);
        if ((d - u * e).squaredNorm() <= r2) return true;
      }
    }
    return false;
  };
  std::size_t kept = 0;
  for (std::size_t k = 0; k < part_list_.size(); ++k) {
    const Part& pt = part_list_[k];
    bool all = pt.short_piece;
    for (std::size_t i = pt.first; all && i < pt.first + pt.count; ++i) all = covered(tmp_[i].p);
    if (!all) part_list_[kept++] = pt;
  }
  part_list_.resize(kept);
}

ContourStatus ContourTracer::trace(std::span<const cloud::Point> slab, const ContourParams& prm,
                                   std::vector<ContourPoint>& out, int& parts, std::span<const cloud::Point> sparse) {
  out.clear();
  parts = 0;
  keys_.clear();
  nodes_.clear();
  part_list_.clear();
  // 1. nodes: one per occupied node_mm cell.
  const double inv = 1.0 / prm.node_mm;
  for (std::size_t i = 0; i < slab.size() && keys_.size() < keys_.capacity(); ++i) {
    keys_.push_back({cell_key_xy(slab[i].x(), slab[i].y(), inv), static_cast<std::uint32_t>(i)});
  }
  std::sort(keys_.begin(), keys_.end(), [](const Key& a, const Key& b) { return a.key < b.key; });
  if (!slab.empty()) origin_ = slab[0].cast<double>();
  for (std::size_t i = 0; i < keys_.size();) {
    std::size_t j = i;
    Node nd{Eigen::Vector2d::Zero(), -1};
    while (j < keys_.size() && keys_[j].key == keys_[i].key) {
      const Eigen::Vector3d q = slab[keys_[j].idx].cast<double>() - origin_;
      nd.s += q;
      nd.ss += Eigen::Matrix<double, 6, 1>(q.x() * q.x(), q.x() * q.y(), q.x() * q.z(), q.y() * q.y(), q.y() * q.z(),
                                           q.z() * q.z());
      ++j;
    }
    nd.n = static_cast<double>(j - i);
    nd.xy = (nd.s / nd.n).head<2>() + origin_.head<2>();
    if (nodes_.size() == nodes_.capacity()) return ContourStatus::Full;
    nodes_.push_back(nd);
    i = j;
  }
  if (nodes_.empty()) return ContourStatus::NoPath;
  onto_plane(prm.z0, prm.node_mm);
  // 2. components (flood fill, links shorter than the gap).
  const double gap2 = prm.part_gap_mm * prm.part_gap_mm;
  int ncomp = 0;
  for (std::size_t s = 0; s < nodes_.size(); ++s) {
    if (nodes_[s].comp >= 0) continue;
    stack_.clear();
    stack_.push_back(static_cast<std::uint32_t>(s));
    nodes_[s].comp = ncomp;
    while (!stack_.empty()) {
      const std::uint32_t u = stack_.back();
      stack_.pop_back();
      for (std::size_t v = 0; v < nodes_.size(); ++v)
        if (nodes_[v].comp < 0 && (nodes_[v].xy - nodes_[u].xy).squaredNorm() <= gap2) {
          nodes_[v].comp = ncomp;
          stack_.push_back(static_cast<std::uint32_t>(v));
        }
    }
    ++ncomp;
  }
  // 3.-5. per component: diameter chain, smooth, orient, resample.
  tmp_.clear();
  std::vector<Eigen::Vector2d>& rs = poly_;
  std::vector<Eigen::Vector2d>& sampled = sampled_;
  for (int c = 0; c < ncomp; ++c) {
    members_.clear();
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].comp == c) members_.push_back(static_cast<std::uint32_t>(i));
    dijkstra(members_[0], members_, gap2);
    std::uint32_t a = members_[0];
    for (std::uint32_t m : members_)
      if (len_[m] > len_[a]) a = m;
    dijkstra(a, members_, gap2);
    std::uint32_t b = a;
    for (std::uint32_t m : members_)
      if (len_[m] > len_[b]) b = m;
    chain_.clear();
    for (std::uint32_t u = b; u != std::numeric_limits<std::uint32_t>::max(); u = prev_[u]) chain_.push_back(u);
    // chain_ runs b..a; orient low-y end first.
    if (nodes_[chain_.front()].xy.y() > nodes_[chain_.back()].xy.y()) std::reverse(chain_.begin(), chain_.end());
    follow_branches(prm.node_mm);
    // A link longer than 3 cells is a gap in the surface: the chain is split
    // there and each piece resampled on its own (no waypoint in the gap).
    const double jump2 = 9.0 * prm.node_mm * prm.node_mm;
    // Which chain nodes belong to a piece of a part's length: a continuation
    // over sparse points stops where it reaches one of another piece (that
    // surface is that piece's).
    for (std::size_t q0 = 0; q0 < chain_.size();) {
      std::size_t q1 = q0 + 1;
      double len = 0;
      while (q1 < chain_.size() && (nodes_[chain_[q1]].xy - nodes_[chain_[q1 - 1]].xy).squaredNorm() <= jump2)
        len += (nodes_[chain_[q1]].xy - nodes_[chain_[q1 - 1]].xy).norm(), ++q1;
      for (std::size_t i = q0; i < q1; ++i) long_piece_[i] = len >= kShortPieceMm ? 1 : 0;
      q0 = q1;
    }
    std::size_t p0 = 0;
    while (p0 < chain_.size()) {
      const std::size_t piece_begin = p0;
      std::size_t p1 = p0 + 1;
      while (p1 < chain_.size() && (nodes_[chain_[p1]].xy - nodes_[chain_[p1 - 1]].xy).squaredNorm() <= jump2) ++p1;
      rs.clear();
      for (std::size_t i = p0; i < p1; ++i) {
        if (i == p0 || i + 1 == p1) {
          rs.push_back(nodes_[chain_[i]].xy);
        } else {
          rs.push_back((nodes_[chain_[i - 1]].xy + nodes_[chain_[i]].xy + nodes_[chain_[i + 1]].xy) / 3.0);
        }
      }
      // The ends of the visible curve, not of its end cells: each end moved
      // out along the chain to the farthest slab point near it (a cell's
      // mean lies up to half a cell inside the curve's end, and where with
      // the cell grid).
      if (rs.size() >= 3) {
        extend_end(slab, rs[0], rs[std::min<std::size_t>(2, rs.size() - 1)], prm.node_mm);
        extend_end(slab, rs[rs.size() - 1], rs[rs.size() - 1 - std::min<std::size_t>(2, rs.size() - 1)], prm.node_mm);
      }
      double piece_len = 0;
      for (std::size_t i = 1; i < rs.size(); ++i) piece_len += (rs[i] - rs[i - 1]).norm();
      p0 = p1;
      // Only a piece of a part's length is continued: a short piece
      // continued over sparse points would cover again what its
      // neighbour's continuation covers (it is dropped below if it is).
      const bool short_piece = piece_len < kShortPieceMm;
      if (!short_piece && rs.size() >= 3) {
        covered_xy_.clear();
        for (std::size_t i = 0; i < chain_.size(); ++i)
          if (long_piece_[i] && (i < piece_begin || i >= p0)) covered_xy_.push_back(nodes_[chain_[i]].xy);
        SparseEndParams sp = prm.sparse_end;
        sp.z0 = prm.z0;
        continue_over_sparse(slab, sparse, covered_xy_, rs, true, sp);
        continue_over_sparse(slab, sparse, covered_xy_, rs, false, sp);
      }
      sampled.clear();
      if (!resample_polyline<Eigen::Vector2d>(rs, prm.spacing_mm, sampled)) return ContourStatus::Full;
      // inward normal: z x tangent, sign chosen so the outward side faces the scanners.
      const std::size_t first = tmp_.size();
      double facing_score = 0;
      for (std::size_t i = 0; i < sampled.size(); ++i) {
        const Eigen::Vector2d t = sampled[std::min(i + 1, sampled.size() - 1)] - sampled[i == 0 ? 0 : i - 1];
        Eigen::Vector2d n(-t.y(), t.x());
        const double nn = n.norm();
        n = nn > 0 ? Eigen::Vector2d(n / nn) : Eigen::Vector2d(-prm.facing);
        facing_score += (-n).dot(prm.facing);
        if (tmp_.size() == tmp_.capacity()) return ContourStatus::Full;
        tmp_.push_back({Eigen::Vector3d(sampled[i].x(), sampled[i].y(), prm.z0), n, 0});
      }
      if (facing_score < 0)
        for (std::size_t i = first; i < tmp_.size(); ++i) tmp_[i].inward = -tmp_[i].inward;
      if (part_list_.size() == part_list_.capacity()) return ContourStatus::Full;
      part_list_.push_back({first, tmp_.size() - first, tmp_[first].p.y(), short_piece});
    }
  }
  drop_covered_short_pieces(prm.node_mm);
  if (part_list_.empty()) return ContourStatus::NoPath;
  std::sort(part_list_.begin(), part_list_.end(), [&](const Part& l, const Part& r) {
    return prm.start_low_y ? l.y_start < r.y_start : l.y_start > r.y_start;
  });
  for (std::size_t k = 0; k < part_list_.size(); ++k) {
    const Part& pt = part_list_[k];
    for (std::size_t i = 0; i < pt.count; ++i) {
      const std::size_t src = prm.start_low_y ? pt.first + i : pt.first + pt.count - 1 - i;
      if (out.size() == out.capacity()) return ContourStatus::Full;
      ContourPoint cp = tmp_[src];
      cp.part = static_cast<int>(k);
      out.push_back(cp);
    }
  }
  parts = static_cast<int>(part_list_.size());
  return ContourStatus::Ok;
}

}  // namespace ovicut::plan
