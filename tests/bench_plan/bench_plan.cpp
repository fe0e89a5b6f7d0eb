// The plan benchmark (docs/benchmarks.md "cut plan"): on one
// carcass's scan folder, in one run,
//   - the streaming bound: every scan file read once (read(2) into a buffer),
//     every point moved into {O2} and written once to a pre-faulted array,
//     on 2 threads;
//   - ovicut's stages as `ovicut plan` runs them (ScanMerger on 2 threads:
//     read + move + voxel insert, fused; centroids; density filter; the
//     planner's landmarks, slabs, cuts and reach check), and the read alone;
//   - the PCL 1.13 pipeline on the same files (pcl_pipeline.hpp), when built
//     with PCL;
// then ovicut's whole pipeline on every carcass folder given, in a row, in
// this process, with the peak (ru_maxrss) and current resident memory after
// each, to show that memory does not grow from carcass to carcass.
//
// Usage: bench_plan --calib calib.json [--config FILE] [--reps R] [--loop-only] DIR [DIR...]
// (the first DIR is timed; all are planned in the memory loop, which runs
// first; --loop-only stops after it, for profiling). Times are wall clock, median (and min) of R runs after a warm-up.
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "algo/cloud/density_filter.hpp"
#include "algo/cloud/rigid.hpp"
#include "algo/plan/landmarks.hpp"
#include "algo/plan/planner.hpp"
#include "app/calibration/calib_json.hpp"
#include "app/planning/plan_params_from_config.hpp"
#include "app/scanning/scan_folder.hpp"
#include "app/support/read_file.hpp"
#include "config/loader.hpp"
#ifdef OVICUT_BENCH_HAVE_PCL
#include "pcl_pipeline.hpp"
#endif

namespace {
using namespace ovicut;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// CPU time of the whole process (all threads), ms.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Stat {
  double med = 0, min = 0, cpu = 0;  // wall median and min, CPU (all threads) median
};
Stat timed(int reps, const std::function<void()>& f) {
  f();  // warm-up: page cache, first-touch pages
  std::vector<double> t, c;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_ms();
    f();
    c.push_back(cpu_ms() - c0);
    t.push_back(ms_since(t0));
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  return {t[t.size() / 2], t.front(), c[c.size() / 2]};
}

long max_rss_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}
long rss_kb() {
  std::ifstream f("/proc/self/statm");
  long size = 0, res = 0;
  f >> size >> res;
  return res * (sysconf(_SC_PAGESIZE) / 1024);
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "bench_plan: %s\n", what.c_str());
  std::exit(1);
}

// The streaming bound: read each file once, move its points, write them once.
class StreamingBound {
 public:
  void prepare(const std::vector<std::string>& files, const std::vector<cloud::RigidF>& M, std::size_t points) {
    files_ = files;
    M_ = M;
    out_.assign(points * 3 + 16, 0.f);  // pre-faulted
    for (auto& b : buf_) b.reserve(points / files.size() * 12 + 4096);
  }
  std::size_t run() {
    std::size_t counts[2] = {0, 0};
    std::vector<std::size_t> first(files_.size() + 1, 0);
    // Output ranges by file, from the sizes of the previous run (or the files).
    for (std::size_t i = 0; i < files_.size(); ++i) first[i + 1] = first[i] + per_file_;
    auto work = [&](std::size_t t) {
      std::vector<char>& buf = buf_[t];
      for (std::size_t i = t; i < files_.size(); i += 2) {
        auto r = app::read_file_bytes(files_[i], buf);
        if (!r) fail(r.error().what);
        const char* end_h = static_cast<const char*>(memmem(buf.data(), buf.size(), "end_header\n", 11));
        if (!end_h) fail(files_[i] + ": no end_header");
        const char* p = end_h + 11;
        const std::size_t n = static_cast<std::size_t>(buf.data() + buf.size() - p) / 12;
        const cloud::RigidF& m = M_[i];
        float* o = out_.data() + 3 * first[i];
        for (std::size_t k = 0; k < n && first[i] + k < first[i + 1]; ++k) {
          float v[3];
          std::memcpy(v, p + 12 * k, 12);
          const cloud::Point q = m.apply(cloud::Point(v[0], v[1], v[2]));
          o[3 * k] = q.x();
          o[3 * k + 1] = q.y();
          o[3 * k + 2] = q.z();
        }
        counts[t] += n;
      }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    return counts[0] + counts[1];
  }
  void set_points_per_file(std::size_t n) { per_file_ = n; }
  [[nodiscard]] float checksum() const { return out_[out_.size() / 2]; }

 private:
  std::vector<std::string> files_;
  std::vector<cloud::RigidF> M_;
  std::vector<float> out_;
  std::vector<char> buf_[2];
  std::size_t per_file_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string calib_file, config_file;
  int reps = 5;
  bool loop_only = false;
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--calib" || a == "--config" || a == "--reps") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--calib") calib_file = v;
      if (a == "--config") config_file = v;
      if (a == "--reps") reps = std::max(1, std::stoi(v));
    } else if (a == "--loop-only") {
      loop_only = true;
    } else if (!a.empty() && a[0] == '-') {
      fail("usage: bench_plan --calib calib.json [--config FILE] [--reps R] DIR [DIR...]");
    } else {
      dirs.push_back(a);
    }
  }
  if (calib_file.empty() || dirs.empty())
    fail("usage: bench_plan --calib calib.json [--config FILE] [--reps R] DIR...");
  const config::CellConfig cfg = config_file.empty() ? config::load_embedded_sim() : config::load_file(config_file);
  auto calib = app::read_calib_json(calib_file);
  if (!calib) fail(calib.error().what);
  const plan::PlanParams prm = app::plan_params_from_config(cfg, calib->Y);
  cloud::CropSet crop;
  app::crop_set_from_config(cfg, crop);
  const auto max_pts = static_cast<std::size_t>(cfg.capacity.max_points_per_scan);
  const auto voxel = static_cast<float>(prm.voxel_mm);

  // What `ovicut plan` allocates, once.
  const auto t_setup = Clock::now();
  app::ScanMerger merger;
  merger.reserve(max_pts, prm.max_voxels, voxel, 2);
  auto planner = std::make_unique<plan::Planner>(prm);
  const double setup_ms = ms_since(t_setup);

  // 1. Every carcass in a row: the plan, and the memory after each.
  std::printf("## memory, carcass after carcass (one process; ovicut plan's objects, reserved once)\n\n");
  std::printf("| carcass | points in | voxels | kept | plan | time ms | peak RSS (ru_maxrss) MB | RSS now MB |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  std::printf("| (after reserve) | | | | | %.1f | %.1f | %.1f |\n", setup_ms, static_cast<double>(max_rss_kb()) / 1024,
              static_cast<double>(rss_kb()) / 1024);
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& dir : dirs) {
      auto scans = app::read_poses(dir, static_cast<std::size_t>(cfg.capacity.max_scans));
      if (!scans) fail(scans.error().what);
      const auto t0 = Clock::now();
      auto merged = merger.merge(dir, *scans, calib->X, calib->Y, crop, {});
      if (!merged) fail(merged.error().what);
      const std::size_t kept = planner->prepare(merger.grid());
      auto res = planner->plan(merged->points_in);
      const double ms = ms_since(t0);
      std::printf("| %s%s | %zu | %zu | %zu | %s | %.1f | %.1f | %.1f |\n", dir.c_str(), pass ? " (again)" : "",
                  merged->points_in, merger.grid().size(), kept, res ? "ok" : res.error().message.data(), ms,
                  static_cast<double>(max_rss_kb()) / 1024, static_cast<double>(rss_kb()) / 1024);
    }

  if (loop_only) return 0;

  // 2. Stage times on the first folder.
  const std::string& dir = dirs.front();
  auto scans = app::read_poses(dir, static_cast<std::size_t>(cfg.capacity.max_scans));
  if (!scans) fail(scans.error().what);
  std::vector<std::string> files;
  std::vector<cloud::RigidF> M;
  for (const auto& s : *scans) {
    files.push_back(dir + "/" + s.file);
    M.push_back(cloud::to_float(cloud::scan_to_base(calib->Y, s.A, calib->X)));
  }
  app::MergeStats ms{};
  const Stat st_merge = timed(reps, [&] {
    auto r = merger.merge(dir, *scans, calib->X, calib->Y, crop, {});
    if (!r) fail(r.error().what);
    ms = *r;
  });
  const std::size_t points = ms.points_in;

  // read alone (ScanReader, 2 threads, each every other file)
  std::vector<app::ScanReader> readers(2);
  for (auto& r : readers) r.reserve(max_pts);
  const Stat st_read = timed(reps, [&] {
    auto work = [&](std::size_t t) {
      for (std::size_t i = t; i < files.size(); i += 2)
        if (auto r = readers[t].read(files[i], files[i]); !r) fail(r.error().what);
    };
    std::thread other(work, 1);
    work(0);
    other.join();
  });

  cloud::PointCloud centroids(prm.max_voxels);
  const Stat st_centroids = timed(reps, [&] {
    centroids.clear();
    merger.grid().centroids(centroids);
  });
  cloud::DensityFilter filter;
  filter.reserve(prm.max_voxels, static_cast<float>(2 * prm.voxel_mm));
  cloud::PointCloud kept(prm.max_voxels);
  const Stat st_filter = timed(reps, [&] { filter.filter(centroids.points(), prm.outlier_k, kept); });
  const Stat st_prepare = timed(reps, [&] { planner->prepare(merger.grid()); });
  plan::Landmarks lm{};
  const Stat st_landmarks = timed(reps, [&] {
    auto r = plan::find_landmarks(planner->filtered(), prm);
    if (r) lm = *r;
  });
  bool plan_ok = false;
  std::string plan_msg;
  const Stat st_plan = timed(reps, [&] {
    auto r = planner->plan(points);
    plan_ok = static_cast<bool>(r);
    plan_msg = r ? "ok" : r.error().message.data();
  });
  plan::PlanParams prm_noreach = prm;
  prm_noreach.check_reach = false;
  auto planner_noreach = std::make_unique<plan::Planner>(prm_noreach);
  planner_noreach->prepare(merger.grid());
  const Stat st_plan_noreach = timed(reps, [&] { (void)planner_noreach->plan(points); });

  // 3. The streaming bound.
  StreamingBound bound;
  bound.prepare(files, M, points);
  bound.set_points_per_file(points / files.size());
  std::size_t streamed = 0;
  const Stat st_bound = timed(reps, [&] { streamed = bound.run(); });

  // 4. PCL.
#ifdef OVICUT_BENCH_HAVE_PCL
  std::array<float, 7> slab_z{};
  {
    const auto z = plan::cut_heights(lm, prm);
    for (std::size_t i = 0; i < 6; ++i) slab_z[i] = static_cast<float>(z[i]);
    slab_z[6] = static_cast<float>(0.5 * (lm.z_neck + lm.z_foreleg));  // stand-in for cut 2's band
  }
  std::vector<Eigen::Matrix4f> M4;
  for (const auto& m : M) {
    Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
    T.topLeftCorner<3, 3>() = m.R;
    T.topRightCorner<3, 1>() = m.t;
    M4.push_back(T);
  }
  const int pcl_reps = std::max(1, std::min(reps, 3));
  std::vector<bench::PclTimes> pt;
  (void)bench::run_pcl_pipeline(files, M4, slab_z, static_cast<float>(prm.slab_mm), voxel, prm.outlier_k);  // warm-up
  for (int r = 0; r < pcl_reps; ++r)
    pt.push_back(bench::run_pcl_pipeline(files, M4, slab_z, static_cast<float>(prm.slab_mm), voxel, prm.outlier_k));
  std::sort(pt.begin(), pt.end(), [](const auto& a, const auto& b) { return a.total_ms() < b.total_ms(); });
  const bench::PclTimes pcl = pt[pt.size() / 2];
#endif

  std::printf("\n## stages: %s, %zu scans, %zu points (%zu streamed), %zu voxels, %zu kept; plan: %s\n\n", dir.c_str(),
              files.size(), points, streamed, merger.grid().size(), planner->filtered().size(), plan_msg.c_str());
  std::printf(
      "wall ms: median of %d (min) [CPU ms of all threads, median] after a warm-up; PCL: median of %d by total\n\n",
      reps,
#ifdef OVICUT_BENCH_HAVE_PCL
      pcl_reps
#else
      0
#endif
  );
  auto cell = [](const Stat& s) {
    char b[48];
    std::snprintf(b, sizeof b, "%.1f (%.1f) [%.1f]", s.med, s.min, s.cpu);
    return std::string(b);
  };
#ifdef OVICUT_BENCH_HAVE_PCL
  auto pc = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", v);
    return std::string(b);
  };
#else
  auto pc = [](double) { return std::string("(no PCL)"); };
  struct {
    double read_ms = 0, merge_ms = 0, voxel_ms = 0, sor_ms = 0, slabs_ms = 0;
    double total_ms() const { return 0; }
    double cpu_ms = 0;
    std::size_t points = 0, voxels = 0, kept = 0;
  } pcl;
#endif
  const double ovi_total = st_merge.med + st_prepare.med + st_plan.med;
  std::printf("| stage | ovicut | PCL 1.13 | streaming bound |\n| --- | --- | --- | --- |\n");
  std::printf("| reserve (grids, readers, planner) | %.1f | - | - |\n", setup_ms);
  std::printf("| read PLY (alone, 2 threads) | %s | %s | |\n", cell(st_read).c_str(), pc(pcl.read_ms).c_str());
  std::printf("| read + move to {O2} + merge | %s (fused with the voxel grid) | %s (transform + concatenate) | %s |\n",
              cell(st_merge).c_str(), pc(pcl.merge_ms).c_str(), cell(st_bound).c_str());
  std::printf("| voxel grid 2 mm | in the merge; centroids %s | %s | |\n", cell(st_centroids).c_str(),
              pc(pcl.voxel_ms).c_str());
  std::printf("| outlier filter k = %d | %s (grid density filter) | %s (SOR) | |\n", prm.outlier_k,
              cell(st_filter).c_str(), pc(pcl.sor_ms).c_str());
  std::printf("| planner prepare (centroids + filter) | %s | | |\n", cell(st_prepare).c_str());
  std::printf("| landmarks (alone) | %s | | |\n", cell(st_landmarks).c_str());
  std::printf("| slabs / cuts / plan | %s (no reach check %s) | %s (7 z-slabs only) | |\n", cell(st_plan).c_str(),
              cell(st_plan_noreach).c_str(), pc(pcl.slabs_ms).c_str());
  const double ovi_cpu = st_merge.cpu + st_prepare.cpu + st_plan.cpu;
  std::printf("| **total** | **%.1f** [%.1f] | **%s** [%s] | **%.1f** [%.1f] |\n", ovi_total, ovi_cpu,
              pc(pcl.total_ms()).c_str(), pc(pcl.cpu_ms).c_str(), st_bound.med, st_bound.cpu);
#ifdef OVICUT_BENCH_HAVE_PCL
  std::printf(
      "\nPCL: %zu points, %zu voxels, %zu kept by SOR; ovicut: %zu voxels, %zu kept. PCL / ovicut: %.1fx wall, %.1fx "
      "CPU\n",
      pcl.points, pcl.voxels, pcl.kept, merger.grid().size(), kept.size(), pcl.total_ms() / ovi_total,
      pcl.cpu_ms / ovi_cpu);
#endif
  std::printf("peak RSS of this process (everything above, PCL included): %.1f MB\n",
              static_cast<double>(max_rss_kb()) / 1024);
  std::printf("bound checksum %g\n", static_cast<double>(bound.checksum()));
  return plan_ok ? 0 : 3;
}
