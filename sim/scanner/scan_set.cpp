#include "sim/scanner/scan_set.hpp"

#include <thread>

#include "sim/carcass/sim_random.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace ovicut::sim {

Pose scanner_in_O2(const config::SimConfig& sim, const Pose& A) { return sim.true_Y.inverse() * A * sim.true_X; }

Expected<void, std::string> simulate_scans(const config::CellConfig& cfg, const CarcassModel& carcass,
                                           std::uint64_t seed, ScanSet& out, const StandError& stand) {
  const std::size_t n = cfg.scan.poses.size();
  if (n == 0) return unexpected(std::string("no scan poses configured (scan.poses)"));
  if (n > static_cast<std::size_t>(cfg.capacity.max_scans))
    return unexpected("scan.poses has " + std::to_string(n) +
                      " poses, more than capacity.max_scans = " + std::to_string(cfg.capacity.max_scans));
  const auto cap = static_cast<std::size_t>(cfg.capacity.max_points_per_scan);
  if (out.clouds.size() < n) out.clouds.resize(n);
  out.clouds.resize(n);
  for (auto& c : out.clouds) c.reserve(cap);
  out.flange.resize(n);
  out.names.resize(n);

  std::vector<Pose> T(n);
  Rng rng(seed ^ 0xA11CEull);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& sp = cfg.scan.poses[i];
    Pose A = sp.flange;
    if (stand.position_mm > 0 || stand.rotation_deg > 0) {
      Vec3 dp, dr;
      for (int k = 0; k < 3; ++k) dp[k] = rng.uniform(-stand.position_mm, stand.position_mm);
      for (int k = 0; k < 3; ++k) dr[k] = deg2rad(rng.uniform(-stand.rotation_deg, stand.rotation_deg));
      const double ang = dr.norm();
      const Mat3 dR = ang > 0 ? Eigen::AngleAxisd(ang, dr / ang).toRotationMatrix() : Mat3::Identity();
      A = Pose{A.R * dR, A.t + dp};
    }
    out.flange[i] = A;
    out.names[i] = "area" + std::to_string(sp.area) + "_scan" + std::to_string(sp.index);
    T[i] = scanner_in_O2(cfg.sim, A);
  }

  const ScannerModel scanner(cfg.scanner, cfg.sim);
  std::vector<std::string> errors(n);
  auto work = [&](std::size_t first, std::size_t step) {
    for (std::size_t i = first; i < n; i += step) {
      auto r = scanner.render(carcass, T[i], splitmix64(seed + 0x100 * (i + 1)), out.clouds[i]);
      if (!r) errors[i] = "scan " + out.names[i] + ": " + r.error();
    }
  };
  std::thread other(work, 1, 2);
  work(0, 2);
  other.join();
  for (const auto& e : errors)
    if (!e.empty()) return unexpected(e);
  return {};
}

}  // namespace ovicut::sim
