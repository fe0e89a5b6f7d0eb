#include "config/loader.hpp"

#include <cstdio>
#include <fstream>
#include <tuple>
#include <sstream>

#include "config/load_sections.hpp"

namespace ovicut::config {

CellConfig load_string(std::string_view text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;
    throw ConfigError(source + ":" + std::to_string(line == 0 ? 1 : line) + ": " + std::string(e.description()));
  }
  CellConfig c;
  c.source = source;
  Section s(root, "", source);
  s.refuse_unknown({"name",     "crop_boxes", "capacity",  "timing", "valve_terminal", "safety",  "scan_link",
                    "cut_link", "scan_robot", "cut_robot", "scan",   "scanner",        "cutting", "calibration",
                    "cutter",   "carcass_id", "paths",     "hmi",    "mqtt",           "sim"});
  c.name = s.string("name");
  // Capacities first: other sections are bounded by them.
  detail::load_capacity(s.table("capacity"), c.capacity);
  detail::load_timing(s.table("timing"), c.timing);
  detail::load_valve_terminal(s.table("valve_terminal"), c.valve_terminal);
  detail::load_safety(s.table("safety"), c.safety);
  detail::load_robot_link(s.table("scan_link"), c.scan_link);
  detail::load_robot_link(s.table("cut_link"), c.cut_link);
  detail::load_robot_model(s.table("scan_robot"), c.scan_robot);
  detail::load_robot_model(s.table("cut_robot"), c.cut_robot);
  detail::load_scan(s.table("scan"), c.scan, static_cast<std::size_t>(c.capacity.max_scans));
  detail::load_scanner(s.table("scanner"), c.scanner);
  detail::load_cutting(s.table("cutting"), c.cutting);
  detail::load_calibration(s.table("calibration"), c.calibration);
  detail::load_cutter(s.table("cutter"), c.cutter);
  detail::load_crop_boxes(s, c.crop_boxes);
  detail::load_carcass_id(s.table("carcass_id"), c.carcass_id);
  detail::load_paths(s.table("paths"), c.paths);
  if (s.has("hmi")) detail::load_hmi(s.table("hmi"), c.hmi);      // optional: no HMI
  if (s.has("mqtt")) detail::load_mqtt(s.table("mqtt"), c.mqtt);  // optional: no publisher
  detail::load_sim(s.table("sim"), c.sim);
  s.finish();
  if (c.calibration.scan_robot_poses.size() > static_cast<std::size_t>(c.capacity.max_calibration_samples)) {
    Section cal = s.table("calibration");
    cal.fail("scan_robot_poses_deg", "has more poses than capacity.max_calibration_samples (expected at most " +
                                         std::to_string(c.capacity.max_calibration_samples) + ")");
  }
  // Calibration poses the robot cannot take would stop calibration mode halfway.
  for (const auto& [key, poses, robot] :
       {std::tuple{"scan_robot_poses_deg", &c.calibration.scan_robot_poses, &c.scan_robot},
        std::tuple{"cut_robot_poses_deg", &c.calibration.cut_robot_poses, &c.cut_robot}}) {
    for (std::size_t i = 0; i < poses->size(); ++i) {
      for (std::size_t a = 0; a < 6; ++a) {
        const double q = (*poses)[i][a], lo = robot->limits.min[a], hi = robot->limits.max[a];
        if (q >= lo && q <= hi) continue;
        Section cal = s.table("calibration");
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "row %zu: axis %zu at %.3f deg is outside the joint limits (expected %.1f..%.1f deg)", i + 1,
                      a + 1, rad2deg(q), rad2deg(lo), rad2deg(hi));
        cal.fail_element(key, i, buf);
      }
    }
  }
  if (c.scan_link.transport == c.cut_link.transport && c.scan_link.transport == LinkTransport::Can &&
      c.scan_link.can_interface == c.cut_link.can_interface && c.scan_link.node_id == c.cut_link.node_id &&
      c.scan_link.frame_base_id == c.cut_link.frame_base_id) {
    Section cut = s.table("cut_link");
    cut.fail("node_id", "equals scan_link.node_id on the same CAN interface (expected distinct node ids)");
  }
  return c;
}

CellConfig load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ":1: cannot open the configuration file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_string(ss.str(), path);
}

CellConfig load_embedded_sim() { return load_string(embedded_sim_toml(), kEmbeddedSimName); }

}  // namespace ovicut::config
