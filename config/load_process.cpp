#include <algorithm>
#include <cmath>
#include <string>

#include "config/load_sections.hpp"

namespace ovicut::config::detail {

void load_scan(Section s, ScanConfig& sc, std::size_t max_scans) {
  sc.hold_s = s.real("hold_s", 0, 60);
  auto poses = s.tables("poses", 1, max_scans);
  sc.poses.clear();
  for (auto& p : poses) {
    ScanPose sp;
    sp.area = p.int32("area", 1, 100);
    sp.index = p.int32("index", 1, 100);
    sp.flange = p.pose_fields();  // position_mm + orientation beside area and index
    for (const auto& q : sc.poses) {
      if (q.area == sp.area && q.index == sp.index) {
        p.fail("index", "area " + std::to_string(sp.area) + " index " + std::to_string(sp.index) +
                            " is given twice (expected each area/index once)");
      }
    }
    p.finish();
    sc.poses.push_back(sp);
  }
  s.finish();
}

namespace {
bool dotted_ipv4(const std::string& a) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= a.size()) {
    const std::size_t dot = std::min(a.find('.', i), a.size());
    const std::string p = a.substr(i, dot - i);
    if (p.empty() || p.size() > 3 || p.find_first_not_of("0123456789") != std::string::npos || std::stoi(p) > 255)
      return false;
    ++parts;
    i = dot + 1;
  }
  return parts == 4;
}

// [scanner] for transport = "genicam": the camera by serial or by address.
void load_genicam_scanner(Section& s, ScannerConfig& c) {
  c.serial = s.optional_string("serial");
  if (!s.has("serial")) s.fail("serial", "is missing (expected the camera's serial number, or \"\" with address)");
  if (c.serial.empty() == c.address.empty()) {
    s.fail("serial", c.serial.empty() ? "and address are both empty (expected one of them)"
                                      : "and address are both set (expected one of them, the other \"\")");
  }
  if (!c.address.empty() && !dotted_ipv4(c.address))
    s.fail("address", "\"" + c.address + "\" is not an IPv4 address (expected e.g. \"192.168.20.10\")");
  c.host = c.address;
  c.port = 3956;  // GVCP
  c.exposure_us = s.real("exposure_us", 0, 1e6);
  const auto pf = s.choice("pixel_format", {"camera", "Coord3D_ABC32f", "Coord3D_C16"});
  c.pixel_format = pf == 0 ? "" : pf == 1 ? "Coord3D_ABC32f" : "Coord3D_C16";
  if (s.has("frame_retries")) c.frame_retries = s.int32("frame_retries", 0, 5);
}
}  // namespace

void load_scanner(Section s, ScannerConfig& c) {
  const auto transport = s.choice("transport", {"none", "tcp", "genicam"});
  c.transport = transport == 1   ? ScannerTransport::Tcp
                : transport == 2 ? ScannerTransport::Genicam
                                 : ScannerTransport::None;
  if (c.transport == ScannerTransport::Genicam) {
    if (!s.has("address")) s.fail("address", "is missing (expected the camera's IPv4 address, or \"\" with serial)");
    c.address = s.optional_string("address");
    load_genicam_scanner(s, c);
  } else {
    c.address = s.string("address");
    const auto colon = c.address.rfind(':');
    const std::string port = colon == std::string::npos ? "" : c.address.substr(colon + 1);
    if (colon == std::string::npos || colon == 0 || port.empty() || port.size() > 5 ||
        port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) < 1 || std::stoi(port) > 65535) {
      s.fail("address",
             "\"" + c.address + "\" is not HOST:PORT with a port 1..65535 (expected e.g. \"192.168.10.20:47300\")");
    }
    c.host = c.address.substr(0, colon);
    if (c.host.size() > 2 && c.host.front() == '[' && c.host.back() == ']')
      c.host = c.host.substr(1, c.host.size() - 2);
    c.port = std::stoi(port);
  }
  c.working_distance_mm = s.real("working_distance_mm", 50, 5000);
  c.range_min_mm = s.real("range_min_mm", 10, 5000);
  c.range_max_mm = s.real("range_max_mm", 10, 10000);
  if (c.range_max_mm <= c.range_min_mm) s.fail("range_max_mm", "must exceed range_min_mm (expected min < max)");
  if (c.working_distance_mm < c.range_min_mm || c.working_distance_mm > c.range_max_mm) {
    s.fail("working_distance_mm", "is outside range_min_mm..range_max_mm (expected it within the working range)");
  }
  c.fov_h_deg = s.real("fov_h_deg", 1, 170);
  c.fov_v_deg = s.real("fov_v_deg", 1, 170);
  c.trigger_timeout_ms = s.int32("trigger_timeout_ms", 10, 60000);
  s.finish();
}

void load_cutting(Section s, CuttingConfig& c) {
  c.neck_ratio = s.real("neck_ratio", 0.0, 1.0);
  c.ratios = s.reals<5>("ratios", 0.0, 1.0);
  for (std::size_t i = 1; i < 5; ++i) {
    if (c.ratios[i] <= c.ratios[i - 1]) s.fail("ratios", "are not increasing (expected cuts 3..7 from low to high)");
  }
  c.slab_mm = s.real("slab_mm", 0.1, 50);
  c.waypoint_spacing_mm = s.real("waypoint_spacing_mm", 1, 200);
  c.cut_depth_mm = s.real("cut_depth_mm", 0, 200);
  c.clearance_mm = s.real("clearance_mm", 0, 1000);
  const auto order = s.integer_list("order", 1, 7, 7, 7);
  std::array<bool, 8> seen{};
  for (std::size_t i = 0; i < 7; ++i) {
    const auto k = static_cast<std::size_t>(order[i]);
    if (seen[k]) s.fail("order", "lists cut " + std::to_string(k) + " twice (expected each of 1..7 once)");
    seen[k] = true;
    c.order[i] = static_cast<int>(k);
  }
  c.start_side = s.choice("start_side", {"low_y", "high_y"}) == 0 ? StartSide::LowY : StartSide::HighY;
  c.centre_radius_mm = s.real("centre_radius_mm", 1, 1000);
  c.voxel_mm = s.real("voxel_mm", 0, 50);
  c.outlier_k = s.int32("outlier_k", 1, 64);
  c.min_slab_points = s.int32("min_slab_points", 2, 100000);
  c.height_min_mm = s.real("height_min_mm", 1, 5000);
  c.height_max_mm = s.real("height_max_mm", 1, 5000);
  if (c.height_max_mm <= c.height_min_mm) s.fail("height_max_mm", "must exceed height_min_mm (expected min < max)");
  c.width_min_mm = s.real("width_min_mm", 1, 5000);
  c.width_max_mm = s.real("width_max_mm", 1, 5000);
  if (c.width_max_mm <= c.width_min_mm) s.fail("width_max_mm", "must exceed width_min_mm (expected min < max)");
  c.facing_max_deg = s.real("facing_max_deg", 0, 90);
  s.finish();
}

void load_cutter(Section s, CutterConfig& c) {
  c.tool = s.pose("tool");
  c.steriliser_dwell_s = s.real("steriliser_dwell_s", 0, 600);
  c.spin_up_ms = s.int32("spin_up_ms", 0, 10000);
  s.finish();
}

void load_crop_boxes(Section& root, std::vector<CropBox>& out) {
  out.clear();
  if (!root.has("crop_boxes")) {
    root.fail("crop_boxes", "missing key (expected crop_boxes = [] or [[crop_boxes]] tables)");
  }
  // An empty inline array is allowed: a cell without fixture in view.
  for (auto& b : root.tables("crop_boxes", 0, 64)) {
    CropBox box;
    box.name = b.string("name");
    const auto mn = b.reals<3>("min_mm", -1e5, 1e5);
    const auto mx = b.reals<3>("max_mm", -1e5, 1e5);
    box.min = Vec3(mn[0], mn[1], mn[2]);
    box.max = Vec3(mx[0], mx[1], mx[2]);
    if ((box.max.array() <= box.min.array()).any())
      b.fail("max_mm", "is not above min_mm on every axis (expected min < max)");
    b.finish();
    out.push_back(box);
  }
}

void load_carcass_id(Section s, CarcassIdConfig& c) {
  c.source = s.choice("source", {"counter", "register"}) == 0 ? CarcassIdSource::Counter : CarcassIdSource::Register;
  c.register_address = s.address("register_address");
  c.first = s.int32("first", 0, 1'000'000'000);
  s.finish();
}

}  // namespace ovicut::config::detail
