// Writes dense simulated scan folders for the plan benchmark (
// docs/benchmarks.md "cut plan"): OUT/calib.json (the simulator's true X and
// Y) and OUT/c1 .. OUT/cK, each one random carcass scanned from the
// configured 25 poses, every scan exactly N points (binary PLY, float x y z).
// Carcass k is the k-th seed (1, 2, ...) whose 25 scans all see the carcass
// (with the shipped poses a short carcass leaves the top area's scans empty);
// its seed is written to OUT/ck/carcass_seed.txt.
//
// Each scan is rendered by the simulator's scanner model with its point
// spacing made fine enough for more than N points (rendered at 2 mm first to
// find the spacing), then N of the returns are kept at random, in scanner
// order. The points are the scanner model's: on the simulated surface, with
// its noise, strays and holes, only denser than the shipped 2 mm.
//
// Usage: bench_plan_gen --out DIR --points N [--carcasses K] [--config FILE]
// An existing carcass folder with the right point count is kept.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "app/calibration/calib_json.hpp"
#include "config/loader.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_folder_writer.hpp"
#include "sim/scanner/scan_set.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace {
using namespace ovicut;
namespace fs = std::filesystem;

[[noreturn]] void usage(const char* what) {
  std::fprintf(stderr, "bench_plan_gen: %s\nusage: bench_plan_gen --out DIR --points N [--carcasses K] [--config F]\n",
               what);
  std::exit(2);
}

// True if DIR/poses.csv exists and the first scan file holds n vertices.
bool folder_ok(const fs::path& dir, std::size_t n, std::size_t scans) {
  std::ifstream poses(dir / "poses.csv");
  if (!poses) return false;
  std::string line;
  std::size_t listed = 0;
  std::string first;
  while (std::getline(poses, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (listed++ == 0) first = line.substr(0, line.find(','));
  }
  if (listed != scans) return false;
  std::ifstream ply(dir / first);
  while (std::getline(ply, line))
    if (line.rfind("element vertex ", 0) == 0) return std::stoull(line.substr(15)) == n;
  return false;
}

// Renders one scan with more than n points and keeps n of them at random.
bool render_exactly(const config::CellConfig& cfg, const sim::CarcassModel& carcass, const Pose& T, std::uint64_t seed,
                    std::size_t n, cloud::PointCloud& big, cloud::PointCloud& out, double& spacing) {
  config::SimConfig sc = cfg.sim;
  sc.point_spacing_mm = 2.0;
  auto r0 = sim::ScannerModel(cfg.scanner, sc).render(carcass, T, seed, big);
  if (std::getenv("BENCH_GEN_VERBOSE"))
    std::fprintf(stderr, "spacing 2 mm: %zu points%s\n", big.size(), r0 ? "" : " (render failed)");
  if (!r0 || big.size() == 0) return false;
  // points ~ 1 / spacing^2; aim 15 % above n
  spacing = 2.0 * std::sqrt(static_cast<double>(big.size()) / (1.15 * static_cast<double>(n)));
  for (int attempt = 0; attempt < 4; ++attempt) {
    sc.point_spacing_mm = spacing;
    auto r = sim::ScannerModel(cfg.scanner, sc).render(carcass, T, seed, big);
    if (std::getenv("BENCH_GEN_VERBOSE"))
      std::fprintf(stderr, "spacing %.3f: %zu points%s\n", spacing, big.size(), r ? "" : " (render failed)");
    if (r && big.size() >= n) break;
    spacing *= r ? 0.95 * std::sqrt(static_cast<double>(big.size()) / (1.15 * static_cast<double>(n))) : 1.1;
  }
  if (big.size() < n) return false;
  std::vector<std::uint32_t> idx(big.size());
  std::iota(idx.begin(), idx.end(), 0u);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    std::uniform_int_distribution<std::size_t> d(i, idx.size() - 1);
    std::swap(idx[i], idx[d(rng)]);
  }
  std::sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(n));
  out.clear();
  for (std::size_t i = 0; i < n; ++i) out.push_back(big[idx[i]]);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir, config_file;
  std::size_t points = 0;
  int carcasses = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(std::string("missing value after ").append(a).c_str());
    const std::string v = argv[++i];
    if (a == "--out")
      out_dir = v;
    else if (a == "--points")
      points = std::stoull(v);
    else if (a == "--carcasses")
      carcasses = std::stoi(v);
    else if (a == "--config")
      config_file = v;
    else
      usage(std::string("unknown option ").append(a).c_str());
  }
  if (out_dir.empty() || points == 0 || carcasses < 1) usage("--out and --points are required");
  const config::CellConfig cfg = config_file.empty() ? config::load_embedded_sim() : config::load_file(config_file);
  fs::create_directories(out_dir);

  app::CalibFile cal;
  cal.method = "robust";
  cal.X = cfg.sim.true_X;
  cal.Y = cfg.sim.true_Y;
  cal.Z = cfg.sim.true_Z;
  cal.samples = cal.samples_total = 50;
  cal.date = app::format_iso8601_utc(std::chrono::system_clock::now());
  if (auto w = app::write_calib_json(out_dir + "/calib.json", cal); !w) {
    std::fprintf(stderr, "bench_plan_gen: %s\n", w.error().what.c_str());
    return 1;
  }

  const std::size_t nscans = cfg.scan.poses.size();
  for (int k = 1; k <= carcasses; ++k) {
    std::string cname = "c";
    cname.append(std::to_string(k));  // (GCC 12 warns falsely on "literal" + std::string)
    const fs::path dir = fs::path(out_dir) / cname;
    if (folder_ok(dir, points, nscans)) {
      std::printf("%s: present (%zu scans x %zu points)\n", dir.c_str(), nscans, points);
      continue;
    }
    // The k-th random carcass (seeds 1, 2, ...) that every scan sees: with
    // the shipped poses a short carcass leaves the top area's scans empty,
    // and an empty scan cannot be made 200,000 points.
    std::uint64_t seed = 0;
    for (int found = 0; found < k;) {
      ++seed;
      const auto probe = sim::CarcassModel::random(seed);
      bool all = true;
      cloud::PointCloud c(static_cast<std::size_t>(cfg.capacity.max_points_per_scan));
      const sim::ScannerModel coarse(cfg.scanner, cfg.sim);
      for (const auto& sp : cfg.scan.poses) {
        auto r = coarse.render(probe, sim::scanner_in_O2(cfg.sim, sp.flange), seed, c);
        if (!r || c.size() < 1000) {
          all = false;
          break;
        }
      }
      if (all) ++found;
    }
    const auto carcass = sim::CarcassModel::random(seed);
    sim::ScanSet set;
    set.clouds.resize(nscans);
    set.flange.resize(nscans);
    set.names.resize(nscans);
    std::vector<int> failed(nscans, 0);
    std::vector<double> spacing(nscans, 0.0);
    auto work = [&](std::size_t first) {
      cloud::PointCloud big(points * 3 + 100000);
      for (std::size_t i = first; i < nscans; i += 2) {
        const auto& sp = cfg.scan.poses[i];
        set.flange[i] = sp.flange;
        set.names[i] =
            std::string("area").append(std::to_string(sp.area)).append("_scan").append(std::to_string(sp.index));
        set.clouds[i].reserve(points);
        const Pose T = sim::scanner_in_O2(cfg.sim, sp.flange);
        const std::uint64_t scan_seed = 1000003ull * seed + i;
        if (!render_exactly(cfg, carcass, T, scan_seed, points, big, set.clouds[i], spacing[i])) failed[i] = 1;
      }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    for (std::size_t i = 0; i < nscans; ++i)
      if (failed[i]) {
        std::fprintf(stderr, "bench_plan_gen: carcass %d scan %zu: could not render %zu points\n", k, i, points);
        return 1;
      }
    if (auto w = sim::write_scan_folder(dir.string(), set, sim::ScanFileFormat::PlyBinary); !w) {
      std::fprintf(stderr, "bench_plan_gen: %s\n", w.error().c_str());
      return 1;
    }
    const auto [mn, mx] = std::minmax_element(spacing.begin(), spacing.end());
    std::printf("%s: carcass seed %llu, %zu scans x %zu points (rendered at %.2f..%.2f mm spacing)\n", dir.c_str(),
                static_cast<unsigned long long>(seed), nscans, points, *mn, *mx);
    std::ofstream(dir / "carcass_seed.txt") << seed << "\n";
  }
  return 0;
}
