// ovicut plan --scans DIR --calib calib.json --out plan.json [--svg F] [--rapid F]
// (spec interfaces.md). Reads only X and Y from calib.json; refuses bad input
// with InputError (exit 2), a refused plan with one line and exit 1, and then
// writes no plan file. Outputs are written atomically.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "algo/cloud/rigid.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/support/atomic_file.hpp"
#include "app/calibration/calib_json.hpp"
#include "app/planning/plan_json.hpp"
#include "app/planning/plan_params_from_config.hpp"
#include "app/planning/plan_rapid.hpp"
#include "app/planning/plan_svg.hpp"
#include "app/scanning/scan_folder.hpp"
#include "algo/plan/planner.hpp"

namespace ovicut::cli {

int run_plan(const config::CellConfig& cfg, const PlanOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2) != 0;
  auto say = [&](const char* what) {
    if (tty) std::fprintf(stderr, "\rplan: %-40s", what);
  };
  if (o.scans.empty() || o.calib.empty() || o.out.empty())
    throw InputError("plan: --scans, --calib and --out are required");
  auto calib = app::read_calib_json(o.calib);
  if (!calib) throw InputError(calib.error().what);
  const auto max_scans = static_cast<std::size_t>(cfg.capacity.max_scans);
  auto scans = app::read_poses(o.scans, max_scans);
  if (!scans) throw InputError(scans.error().what);
  plan::PlanParams prm = app::plan_params_from_config(cfg, calib->Y);
  cloud::CropSet crop;
  if (!app::crop_set_from_config(cfg, crop))
    throw InputError((cfg.source.empty() ? std::string("configuration") : cfg.source) +
                     ": crop_boxes: more than 16 boxes");
  app::ScanMerger merger;
  merger.reserve(static_cast<std::size_t>(cfg.capacity.max_points_per_scan), prm.max_voxels,
                 static_cast<float>(prm.voxel_mm), 2);
  auto planner = std::make_unique<plan::Planner>(prm);
  char line[64];
  auto merged = merger.merge(o.scans, *scans, calib->X, calib->Y, crop, [&](std::size_t d, std::size_t n) {
    std::snprintf(line, sizeof line, "reading scans %zu/%zu", d, n);
    say(line);
  });
  if (!merged) {
    if (tty) std::fputc('\n', stderr);
    throw InputError(merged.error().what);
  }
  say("filtering");
  planner->prepare(merger.grid());
  // the scanner of each scan in {O2}, for the foreleg tip check
  std::vector<Pose> scanners;
  for (const auto& s : *scans) scanners.push_back(cloud::scan_to_base(calib->Y, s.A, calib->X));
  planner->set_scanners(scanners);
  say("planning");
  auto result = planner->plan(merged->points_in);
  if (tty) std::fprintf(stderr, "\r%50s\r", "");
  if (!result) {
    std::fprintf(stderr, "ovicut plan: plan refused: %s\n", result.error().message.data());
    return kExitFailed;
  }
  const plan::Plan& p = **result;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (auto w = app::write_file_atomically(o.out, app::plan_json_text(p, ms)); !w)
    throw EnvironmentError(w.error().what);
  if (!o.svg.empty()) {
    if (auto w =
            app::write_file_atomically(o.svg, app::plan_svg_text(p, planner->filtered(), "ovicut plan: " + o.scans));
        !w)
      throw EnvironmentError(w.error().what);
  }
  if (!o.rapid.empty()) {
    app::RapidOptions ro;
    ro.tool = cfg.cutter.tool;
    ro.speed_mm_s = cfg.cut_robot.speed_mm_s;
    ro.zone_mm = cfg.cut_robot.zone_mm;
    if (auto w = app::write_file_atomically(o.rapid, app::plan_rapid_text(p, ro)); !w)
      throw EnvironmentError(w.error().what);
  }
  if (tty) std::fprintf(stderr, "plan: %zu points in, %zu used, 7 cuts, %.1f ms\n", p.points_in, p.points_used, ms);
  return kExitOk;
}

}  // namespace ovicut::cli
