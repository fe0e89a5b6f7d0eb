// The .xyz parser: one point per line, "x y z" (commas after a number
// allowed, more columns ignored, blank lines and # comments skipped).
#include <algorithm>
#include <array>
#include <string_view>

#include "app/scanning/ply_parse.hpp"
#include "app/scanning/scan_text.hpp"

namespace ovicut::app {

using namespace scan_text;

bool parse_xyz(std::span<const char> bytes, const std::string& name, std::size_t max_points, cloud::PointCloud& out,
               std::string& err) {
  Lines L{bytes};
  std::string_view ln;
  std::array<std::string_view, 16> tok{};
  out.clear();
  const std::size_t cap = std::min(max_points, out.capacity());
  while (L.next(ln)) {
    const std::size_t n = split(ln, tok);
    if (n == 0 || tok[0][0] == '#') continue;
    if (n < 3) return err = at_line(name, L.line, "expected three numbers x y z, found " + std::to_string(n)), false;
    std::array<double, 3> v{};
    for (std::size_t a = 0; a < 3; ++a) {
      std::string_view s = tok[a];
      if (!s.empty() && s.back() == ',') s.remove_suffix(1);
      if (!to_double(s, v[a])) return err = at_line(name, L.line, "bad number \"" + std::string(tok[a]) + "\""), false;
    }
    if (!finite3(v[0], v[1], v[2])) return err = at_line(name, L.line, "NaN or infinite coordinate"), false;
    if (out.size() >= cap)
      return err = at_line(name, L.line, "more points than the capacity of " + std::to_string(cap) + " per scan"),
             false;
    out.push_back(cloud::Point(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])));
  }
  return true;
}

}  // namespace ovicut::app
