#pragma once
// Text helpers the scan parsers share (ply_parse.cpp's header and ascii
// body, xyz_parse.cpp): a line cursor, a blank-separated split, exact number
// parsing, and the file:line / file: byte prefixes of their error messages.
// Internal to app/scanning.
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace ovicut::app::scan_text {

// A cursor over text lines, counting them (1-based).
struct Lines {
  std::span<const char> b;
  std::size_t pos = 0, line = 0;
  bool next(std::string_view& out) {
    if (pos >= b.size()) return false;
    const char* s = b.data() + pos;
    const void* nl = std::memchr(s, '\n', b.size() - pos);
    const std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - s) : b.size() - pos;
    pos += len + (nl ? 1 : 0);
    ++line;
    out = std::string_view(s, len);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    return true;
  }
};

// Splits on blanks into at most N tokens; returns the count (N+1 if more).
template <std::size_t N>
std::size_t split(std::string_view s, std::array<std::string_view, N>& tok) {
  std::size_t n = 0, i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (n == N) return N + 1;
    tok[n++] = s.substr(i, j - i);
    i = j;
  }
  return n;
}

inline bool to_double(std::string_view s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

inline std::string at_line(const std::string& name, std::size_t line, const std::string& what) {
  return name + ":" + std::to_string(line) + ": " + what;
}
inline std::string at_byte(const std::string& name, std::size_t byte, const std::string& what) {
  return name + ": byte " + std::to_string(byte) + ": " + what;
}

// Finite and within float's range: the cloud stores float, and a double
// beyond FLT_MAX would become infinite (undefined behaviour; fuzz finding).
inline bool coord_ok(double v) { return std::isfinite(v) && std::fabs(v) <= std::numeric_limits<float>::max(); }
inline bool finite3(double x, double y, double z) { return coord_ok(x) && coord_ok(y) && coord_ok(z); }

}  // namespace ovicut::app::scan_text
