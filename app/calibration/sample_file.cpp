#include "app/calibration/sample_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "algo/calib/so3.hpp"

namespace ovicut::app {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Checks and re-orthonormalises one matrix; returns an empty string or the reason.
std::string to_pose(const double* m, const char* name, Pose& out) {
  for (int c = 0; c < 4; ++c) {
    const double want = c == 3 ? 1.0 : 0.0;
    if (std::fabs(m[12 + c] - want) > 1e-9)
      return std::string(name) + ": last row is not 0,0,0,1 (element " + std::to_string(c + 1) + " is " +
             fmt(m[12 + c]) + ")";
  }
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m[4 * r + c];
  const double ortho = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (ortho > kSampleOrthoTol)
    return std::string(name) + ": rotation is not orthonormal (max |R^T R - I| = " + fmt(ortho) + ", limit 1e-3)";
  const double det = R.determinant();
  if (std::fabs(det - 1.0) > kSampleOrthoTol)
    return std::string(name) + ": rotation determinant is " + fmt(det) + ", not +1 within 1e-3";
  out.R = calib::nearest_rotation(R);
  out.t = Vec3(m[3], m[7], m[11]);
  return {};
}

}  // namespace

Expected<void, std::string> parse_sample_text(const std::string& text, const std::string& name, std::size_t min_samples,
                                              std::size_t max_samples, const std::string& what, calib::SampleSet& out) {
  out.clear();
  const std::size_t cap = std::min(max_samples, calib::kMaxSamples);
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  auto err = [&](const std::string& m) { return unexpected(name + ":" + std::to_string(lineno) + ": " + m); };
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    double v[48];
    std::size_t count = 0;
    std::size_t pos = 0;
    while (true) {
      const auto comma = t.find(',', pos);
      const std::string field = trim(t.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      if (count < 48) {
        if (field.empty()) return err("field " + std::to_string(count + 1) + " is empty");
        char* end = nullptr;
        errno = 0;
        const double x = std::strtod(field.c_str(), &end);
        if (end == field.c_str() || *end != '\0')
          return err("field " + std::to_string(count + 1) + " is not a number: '" + field + "'");
        if (!std::isfinite(x)) return err("field " + std::to_string(count + 1) + " is not finite: '" + field + "'");
        v[count] = x;
      }
      ++count;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (count != 48)
      return err("expected 48 comma-separated numbers (A, B, C row-major), found " + std::to_string(count));
    calib::Sample s;
    const char* names[3] = {"A", "B", "C"};
    Pose* poses[3] = {&s.A, &s.B, &s.C};
    for (int k = 0; k < 3; ++k) {
      const std::string why = to_pose(v + 16 * k, names[k], *poses[k]);
      if (!why.empty()) return err(why);
    }
    if (out.size() >= cap) return err("more than " + std::to_string(cap) + " samples");
    out.push_back(s);
  }
  if (out.size() < min_samples)
    return err(std::to_string(out.size()) + " samples: " + what + " needs at least " + std::to_string(min_samples));
  return {};
}

Expected<void, std::string> read_sample_file(const std::string& path, std::size_t min_samples, std::size_t max_samples,
                                             const std::string& what, calib::SampleSet& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return unexpected(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) return unexpected(path + ": cannot read: I/O error");
  return parse_sample_text(ss.str(), path, min_samples, max_samples, what, out);
}

}  // namespace ovicut::app
