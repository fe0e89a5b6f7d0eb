// `ovicut design-scan --out FILE`: the scan pose design (sim/scan_design,
// docs/cell.md "Scan pose design"). Plans each envelope carcass from the
// paper's 5 x 5 reference scans with the configuration's planner settings,
// chooses the fewest candidate poses that see what those plans need, and
// writes the `[[scan.poses]]` tables to FILE atomically (nothing at FILE
// but the old file on failure). Prints one line per chosen pose and a
// summary. Exit: 0 written, 1 the design failed (a reference plan refused,
// no usable candidate, over capacity.max_scans), 2 bad options, 4 FILE
// could not be written.
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/planning/plan_params_from_config.hpp"
#include "app/support/atomic_file.hpp"
#include "sim/scan_design/design_scan.hpp"
#include "sim/scanner/scan_pose_design.hpp"

namespace ovicut::cli {

int run_design_scan(const config::CellConfig& cfg, const DesignScanOptions& o) {
  if (o.out.empty()) {
    std::fprintf(stderr, "design-scan: --out FILE is required\n");
    return kExitBadInput;
  }
  if (o.per_family < 1 || o.per_family > 12) {
    std::fprintf(stderr, "design-scan: --carcasses-per-family: %d is outside 1..12\n", o.per_family);
    return kExitBadInput;
  }
  if (!(o.max_spacing_mm >= 1.0 && o.max_spacing_mm <= 20.0)) {
    std::fprintf(stderr, "design-scan: --max-spacing-mm: %g is outside 1..20\n", o.max_spacing_mm);
    return kExitBadInput;
  }
  if (o.landmark_views < 1 || o.landmark_views > 4) {
    std::fprintf(stderr, "design-scan: --landmark-views: %d is outside 1..4\n", o.landmark_views);
    return kExitBadInput;
  }
  if (o.min_gain < 1 || o.min_gain > 100000) {
    std::fprintf(stderr, "design-scan: --min-gain: %d is outside 1..100000\n", o.min_gain);
    return kExitBadInput;
  }
  if (o.hind_views < 1 || o.hind_views > 4) {
    std::fprintf(stderr, "design-scan: --hind-views: %d is outside 1..4\n", o.hind_views);
    return kExitBadInput;
  }
  if (o.tip_views < 1 || o.tip_views > 4) {
    std::fprintf(stderr, "design-scan: --tip-views: %d is outside 1..4\n", o.tip_views);
    return kExitBadInput;
  }
  // Refuse a folder that is not there before the minute of work, not after.
  const std::filesystem::path dir = std::filesystem::path(o.out).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir)) {
    std::fprintf(stderr, "design-scan: --out %s: folder %s does not exist\n", o.out.c_str(), dir.string().c_str());
    return kExitEnvironment;
  }
  config::CellConfig ref = cfg;
  ref.scan.poses = sim::design_scan_poses(cfg.sim, cfg.scanner);  // the paper's 5 x 5: the reference plans
  plan::PlanParams prm = app::plan_params_from_config(ref, ref.sim.true_Y);
  prm.check_reach = false;  // what the scans must show; reach is the cutting robot's
  cloud::CropSet crop;
  app::crop_set_from_config(ref, crop);
  sim::DesignOptions opt;
  opt.per_family = o.per_family;
  opt.max_spacing_mm = o.max_spacing_mm;
  opt.targets.landmark_views = o.landmark_views;
  opt.targets.tip_views = o.tip_views;
  opt.targets.hind_views = o.hind_views;
  opt.min_gain = static_cast<std::size_t>(o.min_gain);
  auto d = sim::design_scan(ref, prm, crop, opt);
  if (!d) {
    std::fprintf(stderr, "design-scan: %s\n", d.error().c_str());
    return kExitFailed;
  }
  const auto& st = d->stats;
  for (std::size_t i = 0; i < d->poses.size(); ++i)
    std::printf("pose %zu: area %d index %d  %s\n", i + 1, d->poses[i].area, d->poses[i].index,
                st.chosen_labels[i].c_str());
  for (std::size_t k = 0; k < sim::kTargetKinds; ++k)
    std::printf("targets %-13s %6zu, %zu with a view left unseen\n",
                sim::target_kind_name(static_cast<sim::TargetKind>(k)), st.kind_targets[k], st.kind_unmet[k]);
  std::printf("greedy gains:");
  for (std::size_t g : st.gains) std::printf(" %zu", g);
  std::printf("\n");
  std::printf(
      "design-scan: %zu poses cover %zu targets (%zu views) on %zu carcasses; %zu views left unseen; %d of "
      "%d candidates usable (%d unreachable, %d in a keep-out volume)\n",
      d->poses.size(), st.targets, st.target_views, st.carcasses.size(), st.shortfall, st.usable_candidates,
      st.candidates.generated, st.candidates.unreachable, st.candidates.collides);
  std::printf("design-scan: tour park -> poses -> park %.2f %s\n", st.tour_s,
              st.tour_timed ? "s of joint moves (at full joint speed)" : "rad of joint distance");
  if (auto w = app::write_file_atomically(o.out, sim::design_toml(*d, opt)); !w) {
    std::fprintf(stderr, "design-scan: %s\n", w.error().what.c_str());
    return kExitEnvironment;
  }
  std::printf("design-scan: wrote %s\n", o.out.c_str());
  return kExitOk;
}

}  // namespace ovicut::cli
