// Reachability over random simulated carcasses with the shipped cell (the
// cutting robot's kinematics and joint limits, the cutter's tool frame):
// every plan accepted, every pose's joints inside the limits and reproducing
// its flange target, one IK branch per cut with no jump between waypoints,
// every transit via-point checked (cutting-scheme.md "Waypoints").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "algo/kinematics/opw.hpp"
#include "algo/plan/tool_frame.hpp"
#include "plan_fixture.hpp"

namespace ovicut {
namespace {

#ifdef OVICUT_SANITIZED
constexpr int kCarcasses = 4;  // the same code 3-5x slower: a few carcasses
#else
constexpr int kCarcasses = 20;
#endif
constexpr double kMaxStepDeg = 60.0;

double max_joint_step(const Joints& a, const Joints& b) {
  double m = 0;
  for (std::size_t i = 0; i < 6; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

std::string text(const Joints& q) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.1f %.1f %.1f %.1f %.1f %.1f] deg", rad2deg(q[0]), rad2deg(q[1]), rad2deg(q[2]),
                rad2deg(q[3]), rad2deg(q[4]), rad2deg(q[5]));
  return b;
}

void expect_pose(const plan::PlanParams& prm, const Vec3& tcp, const Quat& q, const Joints& j, const char* what,
                 int cut) {
  EXPECT_TRUE(prm.limits.contains(j)) << "cut " << cut << " " << what;
  const Pose want = plan::flange_target(Pose{q.toRotationMatrix(), tcp}, prm.tool);
  const Pose got = kin::forward(prm.opw, j);
  EXPECT_LT((got.t - want.t).norm(), 1e-6) << "cut " << cut << " " << what;
  EXPECT_LT((got.R - want.R).norm(), 1e-9) << "cut " << cut << " " << what;
}

TEST(PlanReach, RandomCarcassesAreReachableInOneBranchPerCut) {
  const config::CellConfig& cfg = test::sim_config();
  const plan::PlanParams prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  ASSERT_TRUE(prm.check_reach);
  auto planner = std::make_unique<plan::Planner>(prm);
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  sim::ScanSet set;
  double worst_step = 0;
  for (int i = 0; i < kCarcasses; ++i) {
    const auto seed = static_cast<std::uint64_t>(5000 + i);
    SCOPED_TRACE("carcass seed " + std::to_string(seed));
    const sim::CarcassModel carcass = sim::CarcassModel::random(seed);
    ASSERT_TRUE(sim::simulate_scans(cfg, carcass, seed, set).has_value());
    const std::size_t in = test::merge_set(cfg, set, grid);
    planner->prepare(grid);
    auto res = planner->plan(in);
    ASSERT_TRUE(res.has_value()) << res.error().message.data();
    const plan::Plan& p = **res;
    for (const plan::Cut& c : p.cuts) {
      ASSERT_GE(c.branch, 0) << "cut " << c.id;
      ASSERT_LT(c.branch, kin::kBranchCount);
      ASSERT_TRUE(c.approach.checked && c.retract.checked) << "cut " << c.id;
      expect_pose(prm, c.approach.p, c.approach.q, c.approach.joints, "approach", c.id);
      expect_pose(prm, c.retract.p, c.retract.q, c.retract.joints, "retract", c.id);
      Joints prev = c.approach.joints;
      for (std::size_t k = 0; k < c.waypoints.size(); ++k) {
        const plan::Waypoint& w = c.waypoints[k];
        expect_pose(prm, w.tcp, w.q, w.joints, "waypoint", c.id);
        // One branch held, the joints moving continuously: 10 mm apart no
        // axis turns by more than kMaxStepDeg (a wrist flip would be ~180
        // deg; a turn to stay inside a limit 360). Across the gap between two
        // parts (the hind legs) the cutter turns round to the next start.
        const bool new_part = k > 0 && w.part != c.waypoints[k - 1].part;
        const double step = max_joint_step(prev, w.joints);
        if (!new_part) {
          EXPECT_LT(step, deg2rad(kMaxStepDeg))
              << "cut " << c.id << " waypoint " << k << " joints " << text(prev) << " -> " << text(w.joints);
          worst_step = std::max(worst_step, step);
        }
        prev = w.joints;
      }
      for (const plan::ToolPose& v : c.via) {
        EXPECT_TRUE(v.checked) << "cut " << c.id << " via";
        expect_pose(prm, v.p, v.q, v.joints, "via", c.id);
      }
    }
  }
  std::printf("largest joint step between neighbouring waypoints: %.1f deg\n", rad2deg(worst_step));
}

// A via-point is refused like a waypoint: a cutter so long that the moves
// between cuts cannot be reached names the cut (and the plan is refused).
TEST(PlanReach, UnreachablePlanNamesTheCut) {
  const config::CellConfig& cfg = test::sim_config();
  plan::PlanParams prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  prm.tool.t = Vec3(0, 0, 900);
  auto planner = std::make_unique<plan::Planner>(prm);
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  sim::ScanSet set;
  ASSERT_TRUE(sim::simulate_scans(cfg, sim::CarcassModel::nominal(), 3, set).has_value());
  const std::size_t in = test::merge_set(cfg, set, grid);
  planner->prepare(grid);
  auto res = planner->plan(in);
  ASSERT_FALSE(res.has_value());
  const plan::PlanError& e = res.error();
  EXPECT_EQ(e.code, plan::PlanErrorCode::Unreachable);
  ASSERT_GE(e.cut, 1);
  EXPECT_NE(std::string(e.message.data()).find("cut " + std::to_string(e.cut) + ":"), std::string::npos)
      << e.message.data();
}

}  // namespace
}  // namespace ovicut
