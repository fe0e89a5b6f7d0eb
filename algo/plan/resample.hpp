#pragma once
// Arc-length resampling of a polyline: points at arc length 0, s, 2s, ...
// and the last point (both ends kept; the last step is in (0, s]). Appends
// to out while it has room (reserved capacity); false when out of room.
#include <cmath>
#include <span>
#include <vector>

namespace ovicut::plan {

template <typename V>
bool resample_polyline(std::span<const V> poly, double s, std::vector<V>& out) {
  if (poly.empty()) return true;
  auto put = [&](const V& v) {
    if (out.size() == out.capacity()) return false;
    out.push_back(v);
    return true;
  };
  if (!put(poly[0])) return false;
  double total = 0;
  for (std::size_t i = 1; i < poly.size(); ++i) total += (poly[i] - poly[i - 1]).norm();
  if (total <= 0) return true;
  const double eps = 1e-6 * s;
  double next = s, acc = 0;
  for (std::size_t i = 1; i < poly.size(); ++i) {
    const double seg = (poly[i] - poly[i - 1]).norm();
    while (seg > 0 && next <= acc + seg && next < total - eps) {
      if (!put(poly[i - 1] + (poly[i] - poly[i - 1]) * ((next - acc) / seg))) return false;
      next += s;
    }
    acc += seg;
  }
  return put(poly.back());
}

}  // namespace ovicut::plan
