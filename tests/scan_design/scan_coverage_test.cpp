// The designed scan poses (config/cell.designed.toml, written by `ovicut
// design-scan`) against carcasses across the size envelope, held apart from
// the design's: planned by the real planner, each must keep the planner
// issue's quality (coverage_check.hpp). And a deliberately short pose set
// must fail the same check, so the check can fire. (The shipped
// cell.sim.toml keeps the paper's 25: docs/cell.md says why.)
// To try another design before shipping it:
//   OVICUT_COVERAGE_CONFIG=cell.toml OVICUT_COVERAGE_PER_FAMILY=6 scan_coverage_test
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "config/loader.hpp"
#include "coverage_check.hpp"
#include "sim/scan_design/design_scan.hpp"
#include "sim/scanner/scan_pose_design.hpp"

namespace ovicut {
namespace {

// Envelope carcasses per shape family in CI (under the sanitizers, which run
// the same code 3-5x slower, one).
#ifdef OVICUT_SANITIZED
constexpr int kCiPerFamily = 1;
#else
constexpr int kCiPerFamily = 3;
#endif
constexpr std::uint64_t kTestSeeds = 30000;  // the design used 20000..

config::CellConfig config_under_test() {
  const char* f = std::getenv("OVICUT_COVERAGE_CONFIG");
  return config::load_file(f ? f : OVICUT_SOURCE_DIR "/config/cell.designed.toml");
}

int per_family() {
  const char* e = std::getenv("OVICUT_COVERAGE_PER_FAMILY");
  return e ? std::max(1, std::atoi(e)) : kCiPerFamily;
}

// Checks every envelope carcass; returns how many failed.
int run(const config::CellConfig& cfg, const std::vector<config::ScanPose>& poses, int n, bool expect_pass) {
  const auto reference = sim::design_scan_poses(cfg.sim, cfg.scanner);
  int failed = 0;
  test::CoverageOutcome worst;
  for (const auto& e : sim::envelope_carcasses(n, kTestSeeds)) {
    const sim::CarcassModel carcass = sim::make_carcass(e);
    const auto r = test::check_coverage(cfg, poses, reference, carcass, e.seed);
    std::string what;
    for (const auto& f : r.failures) what += "\n  " + f;
    std::printf(
        "family %d seed %llu (%s): landmarks %.2f (5 x 5: %.2f, tips %.2f), planes %.2f, surface %.2f, edges %+.1f "
        "mm%s\n",
        e.family, static_cast<unsigned long long>(e.seed), e.why.c_str(), r.landmark, r.reference_landmark,
        r.reference_tip, r.plane, r.surface, r.edge, what.c_str());
    if (!r.failures.empty()) ++failed;
    if (!expect_pass && failed > 0) break;  // it fired: enough
    if (expect_pass) {
      EXPECT_TRUE(r.failures.empty()) << "family " << e.family << " seed " << e.seed << what;
    }
  }
  return failed;
}

TEST(ScanCoverage, DesignedPosesKeepThePlanQualityAcrossTheEnvelope) {
  const config::CellConfig cfg = config_under_test();
  ASSERT_LT(cfg.scan.poses.size(), 25u) << "not the designed poses";
  ASSERT_TRUE(sim::check_scan_poses_reachable(cfg.scan.poses, cfg.scan_robot));
  EXPECT_EQ(run(cfg, cfg.scan.poses, per_family(), true), 0);
}

// The fast-scanner file holds the same poses.
TEST(ScanCoverage, FastScanFileHasTheSamePoses) {
  const config::CellConfig a = config::load_file(OVICUT_SOURCE_DIR "/config/cell.designed.toml");
  const config::CellConfig b = config::load_file(OVICUT_SOURCE_DIR "/config/cell.designed.fastscan.toml");
  ASSERT_EQ(a.scan.poses.size(), b.scan.poses.size());
  for (std::size_t i = 0; i < a.scan.poses.size(); ++i) {
    EXPECT_EQ(a.scan.poses[i].area, b.scan.poses[i].area);
    EXPECT_EQ(a.scan.poses[i].index, b.scan.poses[i].index);
    EXPECT_LT((a.scan.poses[i].flange.t - b.scan.poses[i].flange.t).norm(), 1e-9);
  }
  EXPECT_DOUBLE_EQ(a.scan.hold_s, 2.0);
  EXPECT_DOUBLE_EQ(b.scan.hold_s, 0.3);
}

// Without the designed set's top level (its highest scanner positions) the
// hind legs' ends and the upper cuts go unseen or sparse: the check fires.
TEST(ScanCoverage, FailsWithoutTheTopPoses) {
  const config::CellConfig cfg = config_under_test();
  std::vector<config::ScanPose> some;
  for (const auto& p : cfg.scan.poses)
    if (p.area != 1) some.push_back(p);
  ASSERT_LT(some.size(), cfg.scan.poses.size());
  EXPECT_GT(run(cfg, some, 1, false), 0);
}

// The 5 x 5 reference's middle row alone: the check fires.
TEST(ScanCoverage, FailsWithTheMiddleRowAlone) {
  const config::CellConfig cfg = config_under_test();
  std::vector<config::ScanPose> row;
  for (const auto& p : sim::design_scan_poses(cfg.sim, cfg.scanner))
    if (p.area == 3) row.push_back(p);
  EXPECT_GT(run(cfg, row, 1, false), 0);
}

}  // namespace
}  // namespace ovicut
