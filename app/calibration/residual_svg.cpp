#include "app/calibration/residual_svg.hpp"

#include <algorithm>
#include <cstdio>

namespace ovicut::app {
namespace {

std::string f(const char* fmt, double a) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, a);
  return b;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '<')
      o += "&lt;";
    else if (ch == '>')
      o += "&gt;";
    else if (ch == '&')
      o += "&amp;";
    else
      o += ch;
  }
  return o;
}

}  // namespace

std::string residual_svg(const CalibFile& c, const std::string& title) {
  const std::size_t n = std::max<std::size_t>(c.residuals.size(), 1);
  const double W = 900, ph = 220, left = 70, right = 20, top = 50;
  const double bw = (W - left - right) / static_cast<double>(n);
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"560\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n";
  s += "<rect width=\"900\" height=\"560\" fill=\"white\"/>\n";
  s += "<text x=\"450\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" + xml_escape(title) + "</text>\n";
  for (int panel = 0; panel < 2; ++panel) {
    const bool rot = panel == 0;
    const double y0 = top + panel * (ph + 50);
    double vmax = rot ? c.rms_rot_deg : c.rms_mm;
    for (const auto& r : c.residuals) vmax = std::max(vmax, rot ? r.rot_deg : r.mm);
    if (!(vmax > 0)) vmax = 1;
    const double rms = rot ? c.rms_rot_deg : c.rms_mm;
    s += "<text x=\"" + f("%.1f", left) + "\" y=\"" + f("%.1f", y0 - 8) + "\">" +
         (rot ? "rotation residual, deg" : "translation residual, mm") + " (max " + f("%.3g", vmax) + ")</text>\n";
    s += "<line x1=\"" + f("%.1f", left) + "\" y1=\"" + f("%.1f", y0 + ph) + "\" x2=\"" + f("%.1f", W - right) +
         "\" y2=\"" + f("%.1f", y0 + ph) + "\" stroke=\"black\"/>\n";
    for (int k = 0; k <= 4; ++k) {
      const double v = vmax * k / 4.0, y = y0 + ph - ph * k / 4.0;
      s += "<text x=\"" + f("%.1f", left - 6) + "\" y=\"" + f("%.1f", y + 4) + "\" text-anchor=\"end\">" +
           f("%.3g", v) + "</text>\n";
    }
    for (std::size_t i = 0; i < c.residuals.size(); ++i) {
      const auto& r = c.residuals[i];
      const double v = rot ? r.rot_deg : r.mm;
      const double h = ph * v / vmax;
      const double x = left + bw * static_cast<double>(i);
      s += "<rect class=\"" + std::string(r.outlier ? "outlier" : "inlier") + "\" x=\"" + f("%.2f", x + 0.1 * bw) +
           "\" y=\"" + f("%.2f", y0 + ph - h) + "\" width=\"" + f("%.2f", 0.8 * bw) + "\" height=\"" + f("%.2f", h) +
           "\" fill=\"" + (r.outlier ? "#d62728" : "#1f77b4") + "\"><title>sample " + std::to_string(i) + ": " +
           f("%.4g", v) + (rot ? " deg" : " mm") + (r.outlier ? " (outlier)" : "") + "</title></rect>\n";
      if (r.outlier)
        s += "<text x=\"" + f("%.2f", x + 0.5 * bw) + "\" y=\"" + f("%.2f", y0 + ph - h - 3) +
             "\" text-anchor=\"middle\" fill=\"#d62728\">" + std::to_string(i) + "</text>\n";
    }
    const double yr = y0 + ph - ph * rms / vmax;
    s += "<line x1=\"" + f("%.1f", left) + "\" y1=\"" + f("%.2f", yr) + "\" x2=\"" + f("%.1f", W - right) + "\" y2=\"" +
         f("%.2f", yr) + "\" stroke=\"gray\" stroke-dasharray=\"4 3\"/>\n";
    s += "<text x=\"" + f("%.1f", W - right) + "\" y=\"" + f("%.2f", yr - 3) +
         "\" text-anchor=\"end\" fill=\"gray\">rms " + f("%.3g", rms) + "</text>\n";
  }
  s += "<text x=\"" + f("%.1f", left) + "\" y=\"548\">sample index 0.." + std::to_string(n - 1) +
       "; red: rejected outliers</text>\n</svg>\n";
  return s;
}

}  // namespace ovicut::app
