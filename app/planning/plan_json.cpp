#include "app/planning/plan_json.hpp"

#include <array>
#include <cstdio>

namespace ovicut::app {
namespace {

void vec(std::string& s, const Vec3& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.3f, %.3f, %.3f]", v.x(), v.y(), v.z());
  s += b;
}
void quat(std::string& s, const Quat& q) {
  char b[112];
  std::snprintf(b, sizeof b, "[%.7f, %.7f, %.7f, %.7f]", q.w(), q.x(), q.y(), q.z());
  s += b;
}
void joints(std::string& s, const Joints& q) {
  char b[160];
  std::snprintf(b, sizeof b, "[%.4f, %.4f, %.4f, %.4f, %.4f, %.4f]", rad2deg(q[0]), rad2deg(q[1]), rad2deg(q[2]),
                rad2deg(q[3]), rad2deg(q[4]), rad2deg(q[5]));
  s += b;
}
void pose(std::string& s, const plan::ToolPose& t) {
  s += "{\"p\": ";
  vec(s, t.p);
  s += ", \"q\": ";
  quat(s, t.q);
  if (t.checked) {
    s += ", \"joints_deg\": ";
    joints(s, t.joints);
  }
  s += "}";
}
void num(std::string& s, const char* key, double v, const char* fmt = "%.3f") {
  char b[64];
  s += "\"";
  s += key;
  s += "\": ";
  std::snprintf(b, sizeof b, fmt, v);
  s += b;
}

}  // namespace

std::string plan_json_text(const plan::Plan& plan, double plan_time_ms) {
  std::string s;
  s.reserve(256 * 1024);
  const plan::Landmarks& L = plan.landmarks;
  s += "{\n  \"frame\": \"O2\", \"units\": \"mm\",\n  \"landmarks\": {";
  num(s, "z_neck", L.z_neck);
  s += ", ";
  num(s, "z_foreleg", L.z_foreleg);
  s += ", ";
  num(s, "z_hindleg", L.z_hindleg);
  s += ",\n    \"centre\": ";
  vec(s, Vec3(L.centre.x(), L.centre.y(), 0));
  s += ", \"foreleg_tips\": [";
  vec(s, L.foreleg_tip[0]);
  s += ", ";
  vec(s, L.foreleg_tip[1]);
  s += "], ";
  num(s, "body_width_cut4", L.body_width_cut4);
  s += ", ";
  num(s, "facing_deg", L.facing_deg, "%.2f");
  // landmarks.support: the points each landmark rests on and their spread
  s += ",\n    \"support\": {";
  static constexpr std::array<const char*, 5> kSupport{"centre", "z_neck", "foreleg_tip_low_y", "foreleg_tip_high_y",
                                                       "z_hindleg"};
  for (std::size_t k = 0; k < kSupport.size(); ++k) {
    s += k ? ", \"" : "\"";
    s += kSupport[k];
    s += "\": {\"points\": " + std::to_string(L.support[k].points) + ", ";
    num(s, "spread_mm", L.support[k].spread_mm, "%.2f");
    if (k == 2 || k == 3) {  // a tip: how whole its band is seen (band_support.hpp)
      const plan::TipBandSupport& band = L.tip_band[k - 2];
      s += ", ";
      num(s, "band_shift_mm", band.centroid_shift_z_mm, "%.2f");
      s += ", ";
      num(s, "end_radius_mm", band.end_radius_mm, "%.2f");
      s += ", ";
      num(s, "hole_shift_mm", band.hole_shift_z_mm, "%.2f");
      s += ", ";
      num(s, "beyond_seen_mm2", band.beyond_seen_mm2, "%.1f");
    }
    s += "}";
  }
  s += "}},\n  \"order\": [";
  for (std::size_t i = 0; i < plan.order.size(); ++i) s += (i ? ", " : "") + std::to_string(plan.order[i]);
  s += "],\n  \"cuts\": [\n";
  for (std::size_t c = 0; c < plan.cuts.size(); ++c) {
    const plan::Cut& cut = plan.cuts[c];
    s += "    {\"id\": " + std::to_string(cut.id) + ", \"branch\": " + std::to_string(cut.branch) +
         ", \"parts\": " + std::to_string(cut.parts) + ",\n     \"plane\": {\"point\": ";
    vec(s, cut.plane_point);
    s += ", \"normal\": ";
    vec(s, cut.plane_normal);
    s += "},\n     \"via\": [";
    for (std::size_t i = 0; i < cut.via.size(); ++i) {
      if (i) s += ", ";
      pose(s, cut.via[i]);
    }
    s += "],\n     \"approach\": ";
    pose(s, cut.approach);
    s += ",\n     \"waypoints\": [\n";
    for (std::size_t i = 0; i < cut.waypoints.size(); ++i) {
      const plan::Waypoint& w = cut.waypoints[i];
      s += "       {\"p\": ";
      vec(s, w.p);
      s += ", \"q\": ";
      quat(s, w.q);
      s += ", \"tcp\": ";
      vec(s, w.tcp);
      if (cut.branch >= 0) {
        s += ", \"joints_deg\": ";
        joints(s, w.joints);
      }
      s += i + 1 < cut.waypoints.size() ? "},\n" : "}\n";
    }
    s += "     ],\n     \"retract\": ";
    pose(s, cut.retract);
    s += c + 1 < plan.cuts.size() ? "},\n" : "}\n";
  }
  s += "  ],\n  \"points_in\": " + std::to_string(plan.points_in) +
       ", \"points_used\": " + std::to_string(plan.points_used) + ", ";
  num(s, "plan_time_ms", plan_time_ms);
  s += "\n}\n";
  return s;
}

}  // namespace ovicut::app
