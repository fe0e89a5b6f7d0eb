#include "app/planning/plan_svg.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

namespace ovicut::app {
namespace {

constexpr std::array<const char*, 7> kColour{"#d62728", "#ff7f0e", "#2ca02c", "#1f77b4",
                                             "#9467bd", "#8c564b", "#e377c2"};

struct View {
  double x0, y0, scale;  // panel origin (px) and px/mm
  double h0, v0;         // world coordinates at the origin (horizontal min, vertical max)
  int horiz;             // 0: x, 1: y
  [[nodiscard]] double px(const Vec3& p) const { return x0 + (p[horiz] - h0) * scale; }
  [[nodiscard]] double py(const Vec3& p) const { return y0 + (v0 - p.z()) * scale; }
};

void fmt(std::string& s, const char* f, auto... a) {
  char b[512];
  std::snprintf(b, sizeof b, f, a...);
  s += b;
}

}  // namespace

std::string plan_svg_text(const plan::Plan& plan, std::span<const cloud::Point> cloud, const std::string& title) {
  const plan::Landmarks& L = plan.landmarks;
  const Vec3 lo = plan.box_min - Vec3::Constant(40), hi = plan.box_max + Vec3::Constant(40);
  const double W = 1400, H = 1000, top = 60, bottom = 40, label_w = 170;
  const double avail_h = H - top - bottom;
  const double span_y = hi.y() - lo.y(), span_x = hi.x() - lo.x(), span_z = hi.z() - lo.z();
  const double scale = std::min(avail_h / span_z, (W - 3 * label_w) / (span_x + span_y));
  const View front{label_w, top, scale, lo.y(), hi.z(), 1};
  const View side{2 * label_w + span_y * scale, top, scale, lo.x(), hi.z(), 0};
  std::string s;
  s.reserve(2 << 20);
  fmt(s,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      W, H, W, H);
  fmt(s, "<text x=\"20\" y=\"28\" font-size=\"20\" font-weight=\"bold\">%s</text>\n", title.c_str());
  fmt(s,
      "<text x=\"20\" y=\"50\" font-size=\"13\">{O2}, mm. %zu points read, %zu used. Left: seen from the back "
      "(y right, z up). Right: seen from -y (x right, z up).</text>\n",
      plan.points_in, plan.points_used);
  for (const View* v : {&front, &side}) {
    const double w = (v->horiz == 1 ? span_y : span_x) * scale;
    fmt(s, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#f7f7f7\" stroke=\"#bbb\"/>\n", v->x0,
        v->y0, w, span_z * scale);
    fmt(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\" text-anchor=\"middle\">%s</text>\n", v->x0 + w / 2,
        v->y0 + span_z * scale + 18, v->horiz == 1 ? "y (mm) - back view" : "x (mm) - side view");
  }
  // cloud, subsampled to about 12000 dots per view
  const std::size_t step = std::max<std::size_t>(1, cloud.size() / 12000);
  s += "<g fill=\"#8a8a8a\" fill-opacity=\"0.55\">\n";
  for (std::size_t i = 0; i < cloud.size(); i += step) {
    const Vec3 p = cloud[i].cast<double>();
    fmt(s,
        "<rect x=\"%.1f\" y=\"%.1f\" width=\"1.6\" height=\"1.6\"/><rect x=\"%.1f\" y=\"%.1f\" width=\"1.6\" "
        "height=\"1.6\"/>\n",
        front.px(p), front.py(p), side.px(p), side.py(p));
  }
  s += "</g>\n";
  // centre line
  {
    const Vec3 c(L.centre.x(), L.centre.y(), 0);
    fmt(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" stroke-dasharray=\"8 4\"/>\n",
        front.px(c), top, front.px(c), top + span_z * scale);
    fmt(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" stroke-dasharray=\"8 4\"/>\n",
        side.px(c), top, side.px(c), top + span_z * scale);
  }
  // landmarks: dashed lines across both views, labelled at the left
  const std::array<std::pair<const char*, double>, 3> lms{
      {{"z_neck", L.z_neck}, {"z_foreleg", L.z_foreleg}, {"z_hindleg", L.z_hindleg}}};
  for (const auto& [name, z] : lms) {
    const double y = front.py(Vec3(0, 0, z));
    fmt(s,
        "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" stroke-width=\"1.2\" "
        "stroke-dasharray=\"3 3\"/>\n",
        front.x0 - 10, y, side.x0 + span_x * scale + 10, y);
    fmt(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"14\" text-anchor=\"end\" font-weight=\"bold\">%s %.0f mm</text>\n",
        front.x0 - 14, y + 5, name, z);
  }
  for (const Vec3& t : L.foreleg_tip)
    fmt(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"7\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n", front.px(t),
        front.py(t));
  // cuts
  for (const plan::Cut& c : plan.cuts) {
    if (c.waypoints.empty()) continue;
    const char* col = kColour[static_cast<std::size_t>(c.id - 1)];
    for (const View* v : {&front, &side}) {
      fmt(s, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"3\" points=\"", col);
      for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
        if (i > 0 && c.waypoints[i].part != c.waypoints[i - 1].part) {  // separate parts: break the line
          fmt(s, "\"/>\n<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"3\" points=\"", col);
        }
        fmt(s, "%.1f,%.1f ", v->px(c.waypoints[i].p), v->py(c.waypoints[i].p));
      }
      s += "\"/>\n";
      const Vec3& f = c.waypoints.front().p;
      fmt(s,
          "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"11\" fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\" font-size=\"14\" "
          "fill=\"white\" text-anchor=\"middle\" font-weight=\"bold\">%d</text>\n",
          v->px(f) - 14, v->py(f), col, v->px(f) - 14, v->py(f) + 5, c.id);
    }
    if (c.id != 2) {
      const double y = side.py(c.plane_point);
      fmt(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"14\" fill=\"%s\" font-weight=\"bold\">cut %d: z %.0f mm</text>\n",
          side.x0 + span_x * scale + 16, y + 5, col, c.id, c.plane_point.z());
    } else {
      fmt(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"14\" fill=\"%s\" font-weight=\"bold\">cut 2: c to a</text>\n",
          side.x0 + span_x * scale + 16, side.py(c.waypoints.front().p) + 24, col);
    }
  }
  s += "</svg>\n";
  return s;
}

}  // namespace ovicut::app
