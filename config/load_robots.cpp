#include "config/load_sections.hpp"

namespace ovicut::config::detail {

Joints joints_deg(Section& s, const char* key, double lo, double hi) {
  const auto d = s.reals<6>(key, lo, hi);
  Joints q{};
  for (std::size_t i = 0; i < 6; ++i) q[i] = deg2rad(d[i]);
  return q;
}

void load_robot_link(Section s, RobotLinkConfig& l) {
  l.transport = s.choice("transport", {"can", "udp"}) == 0 ? LinkTransport::Can : LinkTransport::Udp;
  l.can_interface = s.string("can_interface");
  if (l.can_interface.size() >= 16)
    s.fail("can_interface", "is longer than 15 characters (expected a Linux interface name)");
  l.udp_local = s.string("udp_local");
  l.udp_remote = s.string("udp_remote");
  for (const char* k : {"udp_local", "udp_remote"}) {
    const std::string& v = (k[4] == 'l') ? l.udp_local : l.udp_remote;
    const auto colon = v.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == v.size())
      s.fail(k, "\"" + v + "\" is not HOST:PORT (expected e.g. \"127.0.0.1:47001\")");
  }
  l.node_id = s.int32("node_id", 1, 15);
  l.frame_base_id = s.int32("frame_base_id", 0, 0x780);  // base + 0x7F must fit 11 bits
  l.path_frames_per_step = s.int32("path_frames_per_step", 1, 1000);
  l.rx_frames_per_step = s.int32("rx_frames_per_step", 1, 4096);
  l.heartbeat_period_ms = s.int32("heartbeat_period_ms", 10, 1000);
  l.heartbeat_timeout_ms = s.int32("heartbeat_timeout_ms", 20, 10000);
  if (l.heartbeat_timeout_ms <= 2 * l.heartbeat_period_ms) {
    s.fail("heartbeat_timeout_ms",
           "must exceed twice heartbeat_period_ms (expected a timeout that tolerates one lost heartbeat)");
  }
  l.ack_timeout_ms = s.int32("ack_timeout_ms", 1, 10000);
  l.command_retries = s.int32("command_retries", 0, 10);
  s.finish();
}

void load_robot_model(Section s, RobotModelConfig& r) {
  r.model = s.string("model");
  {
    Section o = s.table("opw");
    r.opw.a1 = o.real("a1", -1e4, 1e4);
    r.opw.a2 = o.real("a2", -1e4, 1e4);
    r.opw.b = o.real("b", -1e4, 1e4);
    r.opw.c1 = o.real("c1", 0, 1e4);
    r.opw.c2 = o.real("c2", 1, 1e4);
    r.opw.c3 = o.real("c3", 1, 1e4);
    r.opw.c4 = o.real("c4", 0, 1e4);
    r.opw.offsets = joints_deg(o, "offsets_deg", -360, 360);
    const auto signs = o.integer_list("signs", -1, 1, 6, 6);
    for (std::size_t i = 0; i < 6; ++i) {
      if (signs[i] == 0) o.fail("signs", "element " + std::to_string(i) + " is 0 (expected +1 or -1)");
      r.opw.signs[i] = static_cast<int>(signs[i]);
    }
    o.finish();
  }
  {
    Section l = s.table("limits");
    r.limits.min = joints_deg(l, "min_deg", -720, 720);
    r.limits.max = joints_deg(l, "max_deg", -720, 720);
    for (std::size_t i = 0; i < 6; ++i) {
      if (r.limits.min[i] >= r.limits.max[i]) {
        l.fail("max_deg", "axis " + std::to_string(i + 1) + " has max <= min (expected min < max)");
      }
    }
    l.finish();
  }
  r.joint_speed = joints_deg(s, "joint_speed_deg_s", 1, 1000);
  r.joint_accel = joints_deg(s, "joint_accel_deg_s2", 1, 100000);
  r.park = joints_deg(s, "park_deg", -720, 720);
  if (!r.limits.contains(r.park))
    s.fail("park_deg", "is outside the joint limits (expected a park position within [limits])");
  r.speed_mm_s = s.real("speed_mm_s", 1, 5000);
  r.accel_mm_s2 = s.real("accel_mm_s2", 1, 100000);
  r.zone_mm = s.int32("zone_mm", 0, 200);
  s.finish();
}

}  // namespace ovicut::config::detail
