#include "sim/scanner/scanner_model.hpp"

#include <algorithm>
#include <cmath>

#include "sim/carcass/sim_random.hpp"

namespace ovicut::sim {
namespace {
constexpr int kPatch = 8;  // hole patch size, pixels
}

ScannerModel::ScannerModel(const config::ScannerConfig& scanner, const config::SimConfig& sim)
    : scanner_(scanner), sim_(sim) {
  step_ = std::max(sim.point_spacing_mm, 1e-3) / std::max(scanner.working_distance_mm, 1.0);
  cols_ = std::max(1, static_cast<int>(std::lround(deg2rad(scanner.fov_h_deg) / step_)));
  rows_ = std::max(1, static_cast<int>(std::lround(deg2rad(scanner.fov_v_deg) / step_)));
  cos_max_incidence_ = std::cos(deg2rad(sim.scanner_max_incidence_deg));
}

Vec3 ScannerModel::ray(int col, int row) const {
  const double ax = (col + 0.5 - 0.5 * cols_) * step_, ay = (row + 0.5 - 0.5 * rows_) * step_;
  return Vec3(std::tan(ax), std::tan(ay), 1.0).normalized();
}

Expected<std::size_t, std::string> ScannerModel::render(const CarcassModel& carcass, const Pose& T_O2_S,
                                                        std::uint64_t seed, cloud::PointCloud& out) const {
  out.clear();
  const std::uint64_t key = splitmix64(seed ^ 0x5CA77E5ull);
  // Patch grid offset per seed so holes do not line up between scans.
  const auto off_c = static_cast<int>(splitmix64(key + 1) % kPatch),
             off_r = static_cast<int>(splitmix64(key + 2) % kPatch);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (sim_.hole_fraction > 0) {
        const auto pc = static_cast<std::uint64_t>((c + off_c) / kPatch),
                   pr = static_cast<std::uint64_t>((r + off_r) / kPatch);
        Rng patch(key ^ (pr * 0x10001ull + pc * 0x9E37ull + 77));
        if (patch.uniform() < sim_.hole_fraction) continue;
      }
      const Vec3 d_S = ray(c, r);
      const Vec3 d = T_O2_S.R * d_S;
      double t = 0;
      Vec3 n;
      if (!carcass.intersect(T_O2_S.t, d, t, n)) continue;
      if (t < scanner_.range_min_mm || t > scanner_.range_max_mm) continue;
      if (-d.dot(n) < cos_max_incidence_) continue;
      Rng px(key + static_cast<std::uint64_t>(r) * 1000003ull + static_cast<std::uint64_t>(c));
      double tm = t + sim_.scanner_noise_mm * px.normal();
      if (px.uniform() < sim_.stray_fraction) {
        const double ts = t - px.uniform(5.0, 150.0);
        if (ts >= scanner_.range_min_mm) tm = ts;
      }
      const Vec3 p = tm * d_S;
      if (!out.push_back(cloud::Point(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()))))
        return unexpected(std::string("scan has more points than the cloud's capacity of ") +
                          std::to_string(out.capacity()) + " (stopped there)");
    }
  }
  return out.size();
}

}  // namespace ovicut::sim
