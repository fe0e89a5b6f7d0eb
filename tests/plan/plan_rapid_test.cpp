// The RAPID module of a real plan (the nominal simulated carcass, reach
// checked): read back line by line, every robtarget must carry its pose's
// position, its unit scalar-first quaternion and the robconf of its IK
// solution; the moves, fine points and link signals as plan_rapid.hpp says.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "algo/kinematics/opw.hpp"
#include "app/planning/plan_rapid.hpp"
#include "plan_fixture.hpp"

namespace ovicut {
namespace {

struct Target {
  Vec3 p;
  Quat q;
  std::array<int, 4> cf;
};

std::map<std::string, Target> read_targets(const std::string& text) {
  std::map<std::string, Target> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    char name[64];
    double v[7];
    int cf[4];
    const int got = std::sscanf(line.c_str(),
                                " CONST robtarget %63s := [[%lf,%lf,%lf],[%lf,%lf,%lf,%lf],[%d,%d,%d,%d],"
                                "[9E9,9E9,9E9,9E9,9E9,9E9]];",
                                name, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &cf[0], &cf[1], &cf[2], &cf[3]);
    if (got != 12) continue;
    Target t;
    t.p = Vec3(v[0], v[1], v[2]);
    t.q = Quat(v[3], v[4], v[5], v[6]);
    for (std::size_t i = 0; i < 4; ++i) t.cf[i] = cf[i];
    out[name] = t;
  }
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

void expect_target(const std::map<std::string, Target>& t, const std::string& name, const Vec3& p, const Quat& q,
                   const std::array<int, 4>* cf) {
  const auto it = t.find(name);
  ASSERT_NE(it, t.end()) << name << " missing";
  EXPECT_LT((it->second.p - p).norm(), 1e-3 + 1e-9) << name;
  EXPECT_NEAR(it->second.q.norm(), 1.0, 1e-6) << name;
  EXPECT_GE(it->second.q.w(), 0.0) << name;
  EXPECT_NEAR(std::abs(it->second.q.dot(q)), 1.0, 1e-6) << name;  // same rotation, scalar first
  if (cf != nullptr) {
    EXPECT_EQ(it->second.cf, *cf) << name;
  }
}

TEST(PlanRapid, EveryPoseAsARobtargetWithItsRobconf) {
  const config::CellConfig& cfg = test::sim_config();
  const plan::PlanParams prm = app::plan_params_from_config(cfg, cfg.sim.true_Y);
  cloud::VoxelGrid grid;
  grid.reserve(prm.max_voxels, static_cast<float>(prm.voxel_mm));
  sim::ScanSet set;
  ASSERT_TRUE(sim::simulate_scans(cfg, sim::CarcassModel::nominal(), 11, set).has_value());
  const std::size_t in = test::merge_set(cfg, set, grid);
  auto planner = std::make_unique<plan::Planner>(prm);
  planner->prepare(grid);
  auto res = planner->plan(in);
  ASSERT_TRUE(res.has_value()) << res.error().message.data();
  const plan::Plan& p = **res;

  app::RapidOptions o;
  o.tool = cfg.cutter.tool;
  o.speed_mm_s = cfg.cut_robot.speed_mm_s;
  o.zone_mm = cfg.cut_robot.zone_mm;
  const std::string text = app::plan_rapid_text(p, o);
  ASSERT_EQ(text.rfind("MODULE OvicutPlan", 0), 0u);
  EXPECT_NE(text.find("ENDMODULE"), std::string::npos);

  // tooldata from the configured tool frame, quaternion scalar first
  const Quat tq(cfg.cutter.tool.R);
  char tool[160];
  std::snprintf(tool, sizeof tool, "PERS tooldata tCutter := [TRUE,[[%.3f,%.3f,%.3f],[%.7f,%.7f,%.7f,%.7f]]",
                cfg.cutter.tool.t.x(), cfg.cutter.tool.t.y(), cfg.cutter.tool.t.z(), tq.w(), tq.x(), tq.y(), tq.z());
  EXPECT_NE(text.find(tool), std::string::npos) << tool;
  char speed[64];
  std::snprintf(speed, sizeof speed, "CONST speeddata vCut := [%.1f,", cfg.cut_robot.speed_mm_s);
  EXPECT_NE(text.find(speed), std::string::npos);

  const auto targets = read_targets(text);
  std::size_t expected = 0;
  int waypoints = 0;
  for (const plan::Cut& c : p.cuts) {
    SCOPED_TRACE("cut " + std::to_string(c.id));
    expected += c.waypoints.size() + 2 + c.via.size();
    waypoints += static_cast<int>(c.waypoints.size());
    char pre_c[16];
    std::snprintf(pre_c, sizeof pre_c, "c%d_", c.id);
    const std::string pre = pre_c;
    const auto cf_app = kin::robconf(c.approach.joints, c.branch);
    const auto cf_ret = kin::robconf(c.retract.joints, c.branch);
    expect_target(targets, pre + "app", c.approach.p, c.approach.q, &cf_app);
    expect_target(targets, pre + "ret", c.retract.p, c.retract.q, &cf_ret);
    for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "c%d_p%03zu", c.id, i);
      const auto cf = kin::robconf(c.waypoints[i].joints, c.branch);
      EXPECT_EQ(cf[3], c.branch);  // cfx is the branch held along the cut
      expect_target(targets, name, c.waypoints[i].tcp, c.waypoints[i].q, &cf);
    }
    for (std::size_t i = 0; i < c.via.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "c%d_via%zu", c.id, i);
      expect_target(targets, name, c.via[i].p, c.via[i].q, nullptr);
    }
    // one routine per cut, called in the configured order
    char proc[32];
    std::snprintf(proc, sizeof proc, "PROC Cut%d()", c.id);
    EXPECT_NE(text.find(proc), std::string::npos);
  }
  EXPECT_EQ(targets.size(), expected);
  // every waypoint a MoveL at the cut speed; fine at each cut's first and last
  EXPECT_EQ(count(text, ", vCut, "), waypoints);
  EXPECT_EQ(count(text, ", vCut, fine,"), 14);
  EXPECT_EQ(count(text, "SetDO doPathStarted, 1;"), 7);
  EXPECT_EQ(count(text, "SetDO doPathDone, 1;"), 7);
  std::string calls;
  for (int id : p.order) {
    char call[32];
    std::snprintf(call, sizeof call, "    Cut%d;\n", id);
    calls += call;
  }
  EXPECT_NE(text.find("PROC main()\n" + calls + "  ENDPROC"), std::string::npos);
}

}  // namespace
}  // namespace ovicut
