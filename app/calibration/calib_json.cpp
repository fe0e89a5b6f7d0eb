#include "app/calibration/calib_json.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>
#include <vector>

#include <Eigen/SVD>

#include "app/support/atomic_file.hpp"
#include "app/support/json_syntax.hpp"
#include "app/support/read_file.hpp"

namespace ovicut::app {
namespace {

using nlohmann::json;

json pose_json(const Pose& p) {
  const Mat4 m = p.matrix();
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

json std_json(const calib::PoseStd& s) {
  return {{"rotation_deg", {s.rot_deg(0), s.rot_deg(1), s.rot_deg(2)}},
          {"translation_mm", {s.trans_mm(0), s.trans_mm(1), s.trans_mm(2)}}};
}

// Reads the keys of one calib.json without exceptions: the first failure is
// kept as "FILE:LINE: KEY: what" (the line of the key's first appearance)
// and every later read is a no-op.
class KeyReader {
 public:
  KeyReader(const std::string& text, const std::string& name) : text_(text), name_(name) {}

  [[nodiscard]] bool failed() const { return error_.has_value(); }
  [[nodiscard]] const FileError& error() const { return *error_; }

  bool fail(const std::string& key, const std::string& what) {
    if (!error_) {
      const std::string top = key.substr(0, key.find('.'));
      error_ = FileError{name_ + ":" + std::to_string(line_of_key(top)) + ": " + key + ": " + what};
    }
    return false;
  }

  bool number(const json& j, const std::string& key, double& out) {
    if (failed()) return false;
    if (!j.is_number()) return fail(key, "expected a number");
    out = j.get<double>();
    if (!std::isfinite(out)) return fail(key, "not finite");
    return true;
  }

  bool integer(const json& j, const std::string& key, std::int64_t& out) {
    double v = 0;
    if (!number(j, key, v)) return false;
    if (v != std::floor(v) || std::abs(v) > 9e15) return fail(key, "expected a whole number");
    out = static_cast<std::int64_t>(v);
    return true;
  }

  // A 4x4 homogeneous matrix, rotation orthonormal with determinant +1
  // within kRotationTolerance, re-orthonormalised (the nearest rotation).
  bool pose(const json& j, const std::string& key, Pose& out) {
    if (failed()) return false;
    if (!j.is_array() || j.size() != 4) return fail(key, "expected a 4 x 4 array");
    Mat4 m;
    for (int r = 0; r < 4; ++r) {
      const json& row = j[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.size() != 4) return fail(key, "expected a 4 x 4 array");
      for (int c = 0; c < 4; ++c)
        if (!number(row[static_cast<std::size_t>(c)], key, m(r, c))) return false;
    }
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      return fail(key, "last row is not 0,0,0,1");
    Mat3 R = m.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > kCalibRotationTolerance ||
        std::abs(R.determinant() - 1) > kCalibRotationTolerance)
      return fail(key, "rotation is not orthonormal with determinant +1");
    Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R = svd.matrixU() * svd.matrixV().transpose();
    out = Pose{R, m.topRightCorner<3, 1>()};
    return true;
  }

  bool pose_std(const json& j, const std::string& key, calib::PoseStd& s) {
    if (failed()) return false;
    if (!j.is_object()) return fail(key, "expected an object");
    for (const char* part : {"rotation_deg", "translation_mm"}) {
      const std::string k = key + "." + part;
      if (!j.contains(part)) continue;
      const json& a = j.at(part);
      if (!a.is_array() || a.size() != 3) return fail(k, "expected 3 numbers");
      for (std::size_t i = 0; i < 3; ++i)
        if (!number(a[i], k, (part[0] == 'r' ? s.rot_deg : s.trans_mm)(static_cast<int>(i)))) return false;
    }
    return true;
  }

 private:
  std::size_t line_of_key(const std::string& key) const {
    const std::size_t at = text_.find("\"" + key + "\"");
    if (at == std::string::npos) return 1;
    return 1 +
           static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  }

  const std::string& text_;
  const std::string& name_;
  std::optional<FileError> error_;
};

}  // namespace

CalibFile calib_file_from_result(const calib::CalibResult& r) {
  CalibFile c;
  c.method = r.method == calib::Method::Robust ? "robust" : "paper";
  c.X = r.est.X;
  c.Y = r.est.Y;
  c.Z = r.est.Z;
  c.samples = static_cast<int>(r.samples_used);
  c.samples_total = static_cast<int>(r.residuals.size());
  for (auto i : r.outliers) c.outliers.push_back(i);
  c.rms_rot_deg = r.rms_rot_deg;
  c.rms_mm = r.rms_trans_mm;
  c.has_rms = true;
  c.std_X = r.std_X;
  c.std_Y = r.std_Y;
  c.std_Z = r.std_Z;
  c.variance_factor = r.variance_factor;
  c.converged = r.converged;
  c.iterations = r.iterations;
  if (r.method == calib::Method::Paper) c.gradient_norm = r.gradient_norm;
  if (r.noise.estimated) c.noise_estimate = r.noise;
  for (const auto& s : r.residuals) c.residuals.push_back({s.rot_deg, s.trans_mm, s.outlier});
  return c;
}

std::string format_iso8601_utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::optional<std::chrono::system_clock::time_point> parse_iso8601_utc(const std::string& s) {
  std::tm tm{};
  int consumed = 0;
  if (std::sscanf(s.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                  &tm.tm_sec, &consumed) != 6)
    return std::nullopt;
  std::size_t pos = static_cast<std::size_t>(consumed);
  if (pos < s.size() && s[pos] == '.') {
    ++pos;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') ++pos;
  }
  if (pos + 1 != s.size() || s[pos] != 'Z') return std::nullopt;
  if (tm.tm_mon < 1 || tm.tm_mon > 12 || tm.tm_mday < 1 || tm.tm_mday > 31 || tm.tm_hour > 23 || tm.tm_min > 59 ||
      tm.tm_sec > 60)
    return std::nullopt;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t tt = timegm(&tm);
  if (tt == static_cast<std::time_t>(-1)) return std::nullopt;
  return std::chrono::system_clock::from_time_t(tt);
}

std::string calib_json_text(const CalibFile& c) {
  json j;
  j["method"] = c.method;
  j["X"] = pose_json(c.X);
  j["Y"] = pose_json(c.Y);
  j["Z"] = pose_json(c.Z);
  j["samples"] = c.samples;
  j["samples_total"] = c.samples_total;
  j["outliers"] = c.outliers;
  j["residual_rms"] = {{"rotation_deg", c.rms_rot_deg}, {"translation_mm", c.rms_mm}};
  j["std"] = {{"X", std_json(c.std_X)}, {"Y", std_json(c.std_Y)}, {"Z", std_json(c.std_Z)}};
  j["solve_time_us"] = c.solve_time_us;
  j["date"] = c.date;
  if (c.converged) j["converged"] = *c.converged;
  if (c.iterations) j["iterations"] = *c.iterations;
  if (c.gradient_norm) j["gradient_norm"] = *c.gradient_norm;
  j["variance_factor"] = c.variance_factor;
  j["noise_rot_deg"] = c.noise_rot_deg;
  j["noise_mm"] = c.noise_mm;
  if (const auto& n = c.noise_estimate)
    j["noise_estimate"] = {{"rotation_deg", n->rot_deg},
                           {"rotation_deg_std", n->rot_deg_std},
                           {"translation_mm", n->trans_mm},
                           {"translation_mm_std", n->trans_mm_std},
                           {"orientation_deg", n->orient_deg},
                           {"orientation_deg_std", n->orient_deg_std},
                           {"redundancy_rotation", n->redundancy_rot},
                           {"redundancy_translation", n->redundancy_trans},
                           {"prior_variance_factor", n->prior_variance_factor}};
  json res = json::array();
  for (const auto& r : c.residuals)
    res.push_back({{"rotation_deg", r.rot_deg}, {"translation_mm", r.mm}, {"outlier", r.outlier}});
  j["residuals"] = res;
  return j.dump(2) + "\n";
}

Expected<void, FileError> write_calib_json(const std::string& path, const CalibFile& c) {
  return write_file_atomically(path, calib_json_text(c));
}

Expected<CalibFile, FileError> parse_calib_json(const std::string& text, const std::string& name) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    const std::size_t byte = json_syntax_error_byte(text);
    return unexpected(FileError{name + ":" + std::to_string(line_of_byte(text, byte)) + ": not valid JSON (byte " +
                                std::to_string(byte) + ")"});
  }
  if (!j.is_object()) return unexpected(FileError{name + ":1: expected a JSON object"});
  CalibFile c;
  KeyReader rd(text, name);
  for (const char* k : {"X", "Y"})
    if (!j.contains(k)) rd.fail(k, "missing");
  if (!rd.failed()) rd.pose(j.at("X"), "X", c.X);
  if (!rd.failed()) rd.pose(j.at("Y"), "Y", c.Y);
  if (j.contains("Z")) rd.pose(j.at("Z"), "Z", c.Z);
  if (j.contains("method")) {
    if (!j.at("method").is_string())
      rd.fail("method", "expected a string");
    else
      c.method = j.at("method").get<std::string>();
  }
  std::int64_t n = 0;
  if (j.contains("samples") && rd.integer(j.at("samples"), "samples", n)) c.samples = static_cast<int>(n);
  if (j.contains("samples_total") && rd.integer(j.at("samples_total"), "samples_total", n))
    c.samples_total = static_cast<int>(n);
  if (j.contains("outliers")) {
    const json& o = j.at("outliers");
    if (!o.is_array()) rd.fail("outliers", "expected an array");
    for (std::size_t i = 0; !rd.failed() && o.is_array() && i < o.size(); ++i)
      if (rd.integer(o[i], "outliers", n)) c.outliers.push_back(static_cast<int>(n));
  }
  if (j.contains("residual_rms")) {
    const json& r = j.at("residual_rms");
    if (!r.is_object() || !r.contains("rotation_deg") || !r.contains("translation_mm")) {
      rd.fail("residual_rms", "expected {rotation_deg, translation_mm}");
    } else {
      c.has_rms = rd.number(r.at("rotation_deg"), "residual_rms.rotation_deg", c.rms_rot_deg) &&
                  rd.number(r.at("translation_mm"), "residual_rms.translation_mm", c.rms_mm);
    }
  }
  if (j.contains("std")) {
    const json& s = j.at("std");
    if (!s.is_object()) {
      rd.fail("std", "expected an object");
    } else {
      if (s.contains("X")) rd.pose_std(s.at("X"), "std.X", c.std_X);
      if (s.contains("Y")) rd.pose_std(s.at("Y"), "std.Y", c.std_Y);
      if (s.contains("Z")) rd.pose_std(s.at("Z"), "std.Z", c.std_Z);
    }
  }
  if (j.contains("solve_time_us")) rd.integer(j.at("solve_time_us"), "solve_time_us", c.solve_time_us);
  if (j.contains("date")) {
    if (!j.at("date").is_string())
      rd.fail("date", "expected an ISO-8601 UTC string");
    else
      c.date = j.at("date").get<std::string>();
  }
  if (j.contains("converged") && j.at("converged").is_boolean()) c.converged = j.at("converged").get<bool>();
  if (j.contains("iterations") && rd.integer(j.at("iterations"), "iterations", n)) c.iterations = static_cast<int>(n);
  double v = 0;
  if (j.contains("gradient_norm") && rd.number(j.at("gradient_norm"), "gradient_norm", v)) c.gradient_norm = v;
  if (j.contains("variance_factor")) rd.number(j.at("variance_factor"), "variance_factor", c.variance_factor);
  if (j.contains("noise_rot_deg")) rd.number(j.at("noise_rot_deg"), "noise_rot_deg", c.noise_rot_deg);
  if (j.contains("noise_mm")) rd.number(j.at("noise_mm"), "noise_mm", c.noise_mm);
  if (j.contains("residuals")) {
    const json& a = j.at("residuals");
    if (!a.is_array()) rd.fail("residuals", "expected an array");
    for (std::size_t i = 0; !rd.failed() && a.is_array() && i < a.size(); ++i) {
      const json& r = a[i];
      if (!r.is_object()) {
        rd.fail("residuals", "expected objects");
        break;
      }
      CalibFile::Residual x;
      if (r.contains("rotation_deg")) rd.number(r.at("rotation_deg"), "residuals.rotation_deg", x.rot_deg);
      if (r.contains("translation_mm")) rd.number(r.at("translation_mm"), "residuals.translation_mm", x.mm);
      if (r.contains("outlier") && r.at("outlier").is_boolean()) x.outlier = r.at("outlier").get<bool>();
      c.residuals.push_back(x);
    }
  }
  if (rd.failed()) return unexpected(rd.error());
  return c;
}

Expected<CalibFile, FileError> read_calib_json(const std::string& path) {
  std::vector<char> buf;
  auto r = read_file_bytes(path, buf);
  if (!r) return unexpected(r.error());
  return parse_calib_json(std::string(buf.data(), buf.size()), path);
}

Expected<void, std::string> check_validity(const CalibFile& c, const config::CalibrationConfig& cfg,
                                           std::chrono::system_clock::time_point now_utc) {
  char buf[200];
  const auto when = parse_iso8601_utc(c.date);
  if (!when) return unexpected(std::string("calibration has no valid date ('") + c.date + "')");
  const double age_days = std::chrono::duration<double>(now_utc - *when).count() / 86400.0;
  if (age_days > cfg.max_age_days) {
    std::snprintf(buf, sizeof buf, "calibration is %.1f days old (limit %d days)", age_days, cfg.max_age_days);
    return unexpected(std::string(buf));
  }
  if (age_days < -1.0) {
    std::snprintf(buf, sizeof buf, "calibration is dated %.1f days in the future", -age_days);
    return unexpected(std::string(buf));
  }
  if (!c.has_rms) return unexpected(std::string("calibration has no residual_rms"));
  if (!(c.rms_rot_deg <= cfg.max_residual_rot_deg)) {
    std::snprintf(buf, sizeof buf, "calibration rotation residual %.3g deg rms exceeds the limit %.3g deg",
                  c.rms_rot_deg, cfg.max_residual_rot_deg);
    return unexpected(std::string(buf));
  }
  if (!(c.rms_mm <= cfg.max_residual_mm)) {
    std::snprintf(buf, sizeof buf, "calibration translation residual %.3g mm rms exceeds the limit %.3g mm", c.rms_mm,
                  cfg.max_residual_mm);
    return unexpected(std::string(buf));
  }
  return {};
}

}  // namespace ovicut::app
