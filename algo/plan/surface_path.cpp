#include "algo/plan/surface_path.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "algo/cloud/normals.hpp"
#include "algo/plan/resample.hpp"

namespace ovicut::plan {
namespace {
// The band's index: cells of about 4 x 4 points of a 2 mm voxel surface;
// up to 2^18 cells (1 MB), coarser for a band longer than ~1.3 m.
constexpr float kCellMm = 8.f;
constexpr std::size_t kMaxCells = std::size_t{1} << 18;
}  // namespace

void SurfacePath::reserve(std::size_t max_band, std::size_t max_out) {
  band_.reserve(max_band);
  index_.reserve(max_band, kMaxCells);
  line_.reserve(max_out);
  path_.reserve(max_out);
}

bool SurfacePath::build(std::span<const cloud::Point> cloud, const Vec3& c, const Vec3& a,
                        const Eigen::Vector2d& centre, double spacing_mm, double band_mm, Cut& cut) {
  cut.waypoints.clear();
  band_.clear();
  const Eigen::Vector3f cf = c.cast<float>(), af = a.cast<float>();
  const Eigen::Vector3f d = af - cf;
  const float L2 = d.squaredNorm();
  const float b2 = static_cast<float>(band_mm * band_mm);
  for (const auto& p : cloud) {
    const float t = L2 > 0 ? std::clamp((p - cf).dot(d) / L2, 0.f, 1.f) : 0.f;
    if ((p - (cf + t * d)).squaredNorm() <= b2 && !band_.push_back(p)) break;
  }
  if (band_.size() < 16) return false;
  if (!index_.build(band_.points(), kCellMm)) return false;
  const double L = (a - c).norm();
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(L / spacing_mm)));
  if (n + 1 > line_.capacity()) return false;
  line_.clear();
  line_.push_back(c);
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3 q = c + (a - c) * (static_cast<double>(i) / static_cast<double>(n));
    line_.push_back(band_[index_.nearest(q.cast<float>())].cast<double>());
  }
  line_.push_back(a);
  path_.clear();
  if (!resample_polyline<Vec3>(line_, spacing_mm, path_)) return false;
  // Resampling interpolates between surface points; put the inner points
  // back on the surface (where a projection jumped, the chord left it).
  for (std::size_t i = 1; i + 1 < path_.size(); ++i)
    path_[i] = band_[index_.nearest(path_[i].cast<float>())].cast<double>();
  if (path_.size() > cut.waypoints.capacity()) return false;
  // least-squares plane
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : path_) mean += p;
  mean /= static_cast<double>(path_.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : path_) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  Vec3 mean_out = Vec3::Zero();
  for (const Vec3& p : path_) {
    Waypoint w;
    w.p = p;
    const Eigen::Vector3f inside(static_cast<float>(centre.x()), static_cast<float>(centre.y()),
                                 static_cast<float>(p.z()));
    Vec3 nrm = cloud::normal_at(index_, p.cast<float>(), 16, inside).cast<double>();
    if (nrm.norm() < 0.5) {
      nrm = Vec3(p.x() - centre.x(), p.y() - centre.y(), 0);
      nrm = nrm.norm() > 0 ? Vec3(nrm.normalized()) : Vec3(Vec3::UnitX());
    }
    w.outward = nrm;
    mean_out += nrm;
    cut.waypoints.push_back(w);
  }
  Vec3 normal;
  const double l0 = es.eigenvalues()(0), l1 = es.eigenvalues()(1);
  if (l1 > 1e-6 && l1 > 25.0 * std::max(l0, 0.0) && l1 > 1.0 * static_cast<double>(path_.size())) {
    normal = es.eigenvectors().col(0);
  } else {
    normal = (a - c).cross(mean_out);
    if (normal.norm() < 1e-9) normal = es.eigenvectors().col(0);
    normal.normalize();
  }
  // sign: right-handed with the travel and the outward normal (as the fallback)
  if (normal.dot((a - c).cross(mean_out)) < 0) normal = -normal;
  cut.plane_point = mean;
  cut.plane_normal = normal;
  return true;
}

}  // namespace ovicut::plan
