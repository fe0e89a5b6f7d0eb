// CycleTiming::timeline_svg: one carcass cycle as an SVG, one lane per robot,
// the clamps and the cutter (cycle_timing.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/simulation/cycle_phases.hpp"
#include "app/simulation/cycle_timing.hpp"

namespace ovicut::simulation {

using app::Phase;
using namespace cycle_phases;

namespace {
const char* activity_colour(Lane lane, std::uint8_t code) {
  if (lane == Lane::Phase) {
    switch (static_cast<Phase>(code)) {
      case Phase::Clamp:
      case Phase::Unclamp:
        return "#9e9e9e";
      case Phase::ScanMove:
        return "#90caf9";
      case Phase::ScanSettle:
      case Phase::ScanAcquire:
        return "#1e88e5";
      case Phase::ScanPark:
        return "#bbdefb";
      case Phase::Plan:
        return "#ffd54f";
      case Phase::CutTransit:
        return "#ffab91";
      case Phase::CutSpinUp:
      case Phase::CutSpinDown:
        return "#ff7043";
      case Phase::CutRun:
        return "#d84315";
      case Phase::CutterPark:
        return "#ffccbc";
      case Phase::Sterilise:
        return "#66bb6a";
      default:
        return "#e0e0e0";
    }
  }
  switch (static_cast<Activity>(code)) {
    case Activity::JointMove:
      return lane == Lane::ScanRobot ? "#90caf9" : "#ffccbc";
    case Activity::ScanHold:
      return "#1e88e5";
    case Activity::Transit:
      return "#ffab91";
    case Activity::Cutting:
      return "#d84315";
    case Activity::Retract:
      return "#8d6e63";
    case Activity::Sterilise:
      return "#66bb6a";
    case Activity::ClampMoving:
      return "#bdbdbd";
    case Activity::Clamped:
      return "#616161";
    case Activity::CutterOn:
      return "#c62828";
    default:
      return "#e0e0e0";
  }
}

std::string label(const TimeSegment& s) {
  const char* name =
      s.lane == Lane::Phase ? app::to_string(static_cast<Phase>(s.code)) : to_string(static_cast<Activity>(s.code));
  char buf[64];
  if (s.lane == Lane::Phase && s.index >= 0) {
    std::snprintf(buf, sizeof buf, "%s %d", name, s.index);
  } else {
    std::snprintf(buf, sizeof buf, "%s", name);
  }
  return buf;
}
}  // namespace

std::string CycleTiming::timeline_svg(std::uint32_t carcass) const {
  const auto m = by_carcass(segments_);
  if (m.empty()) return "";
  if (carcass == 0 || m.find(carcass) == m.end()) {
    carcass = m.begin()->first;
    for (const auto& [id, c] : m)
      if (complete(c) && id != m.begin()->first) {
        carcass = id;
        break;
      }
  }
  const CarcassPhases& c = m.at(carcass);
  // The carcass's cycle and a margin either side (the neighbours' overlap shows).
  const double t0 = std::max(0.0, c.start - 3.0), t1 = c.end + 3.0;
  const double span = t1 - t0;
  const double left = 130, width = 1400, lane_h = 34, top = 50;
  const double px = width / span;
  const char* lane_names[kLaneCount] = {"cycle phase", "scanning robot", "cutting robot", "clamps", "cutter"};
  std::string o;
  char buf[512];
  const double h = top + kLaneCount * (lane_h + 10) + 60;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
                "font-size=\"11\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                left + width + 20, h);
  o += buf;
  const Totals tt = totals(c);
  std::snprintf(buf, sizeof buf,
                "<text x=\"10\" y=\"20\" font-size=\"14\">carcass %u: cycle %.1f s (scan %.1f s over %d poses, "
                "cuts %.1f s, sterilise %.1f s)</text>\n",
                carcass, tt.cycle, tt.scan_move + tt.scan_hold + tt.scan_acquire, tt.scans,
                tt.transit + tt.run + tt.spin, tt.sterilise);
  o += buf;
  for (int l = 0; l < kLaneCount; ++l) {
    const double y = top + l * (lane_h + 10);
    std::snprintf(buf, sizeof buf,
                  "<text x=\"10\" y=\"%.1f\">%s</text>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
                  "fill=\"#f5f5f5\"/>\n",
                  y + lane_h / 2 + 4, lane_names[l], left, y, width, lane_h);
    o += buf;
  }
  for (const auto& s : segments_) {
    if (s.t1 <= t0 || s.t0 >= t1) continue;
    if (s.lane == Lane::Phase && static_cast<Phase>(s.code) == Phase::None) continue;
    const double a = std::max(s.t0, t0), b = std::min(s.t1, t1);
    const double x = left + (a - t0) * px, w = std::max((b - a) * px, 0.5);
    const double y = top + static_cast<int>(s.lane) * (lane_h + 10);
    const std::string lb = label(s);
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%.2f\" y=\"%.1f\" width=\"%.2f\" height=\"%.1f\" fill=\"%s\"><title>carcass %u: %s, "
                  "%.2f s (%.2f-%.2f)</title></rect>\n",
                  x, y, w, lane_h, activity_colour(s.lane, s.code), s.carcass, lb.c_str(), s.t1 - s.t0, s.t0, s.t1);
    o += buf;
    if (w > 6.5 * static_cast<double>(lb.size())) {
      std::snprintf(buf, sizeof buf, "<text x=\"%.2f\" y=\"%.1f\" fill=\"black\">%s</text>\n", x + 2,
                    y + lane_h / 2 + 4, lb.c_str());
      o += buf;
    }
  }
  // Time axis: a tick every 5 s from the carcass's start.
  const double axis_y = top + kLaneCount * (lane_h + 10) + 5;
  for (double t = c.start; t <= t1; t += 5.0) {
    const double x = left + (t - t0) * px;
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\"/>\n<text x=\"%.1f\" "
                  "y=\"%.1f\" text-anchor=\"middle\">%.0f s</text>\n",
                  x, top - 5, x, axis_y, x, axis_y + 14, t - c.start);
    o += buf;
  }
  o += "</svg>\n";
  return o;
}

}  // namespace ovicut::simulation
