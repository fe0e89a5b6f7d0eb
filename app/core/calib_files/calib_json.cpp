#include "app/core/calib_files/calib_json.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/core/calib_files/atomic_file.hpp"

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

struct KeyError {
  std::string key, what;
};

Pose pose_from(const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 4) throw KeyError{key, "expected a 4 x 4 array"};
  Mat4 m;
  for (int r = 0; r < 4; ++r) {
    const json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != 4) throw KeyError{key, "expected a 4 x 4 array"};
    for (int c = 0; c < 4; ++c) {
      const json& v = row[static_cast<std::size_t>(c)];
      if (!v.is_number()) throw KeyError{key, "element is not a number"};
      m(r, c) = v.get<double>();
      if (!std::isfinite(m(r, c))) throw KeyError{key, "element is not finite"};
    }
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    throw KeyError{key, "last row is not 0,0,0,1"};
  Pose p = Pose::from_matrix(m);
  if ((p.R.transpose() * p.R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-6 || p.R.determinant() < 0)
    throw KeyError{key, "rotation is not orthonormal with determinant +1"};
  return p;
}

double num(const json& j, const std::string& key) {
  if (!j.is_number()) throw KeyError{key, "expected a number"};
  return j.get<double>();
}

calib::PoseStd std_from(const json& j, const std::string& key) {
  calib::PoseStd s;
  if (!j.is_object()) throw KeyError{key, "expected an object"};
  for (const char* part : {"rotation_deg", "translation_mm"}) {
    const std::string k = key + "." + part;
    if (!j.contains(part)) continue;
    const json& a = j.at(part);
    if (!a.is_array() || a.size() != 3) throw KeyError{k, "expected 3 numbers"};
    for (std::size_t i = 0; i < 3; ++i) (part[0] == 'r' ? s.rot_deg : s.trans_mm)(static_cast<int>(i)) = num(a[i], k);
  }
  return s;
}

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

Expected<void, std::string> write_calib_json(const std::string& path, const CalibFile& c) {
  return write_file_atomically(path, calib_json_text(c));
}

Expected<CalibFile, std::string> parse_calib_json(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t upto = std::min<std::size_t>(e.byte, text.size());
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto ? upto - 1 : 0), '\n');
    return unexpected(name + ":" + std::to_string(line) + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) return unexpected(name + ":1: expected a JSON object");
  CalibFile c;
  try {
    for (const char* k : {"X", "Y"})
      if (!j.contains(k)) throw KeyError{k, "missing"};
    c.X = pose_from(j.at("X"), "X");
    c.Y = pose_from(j.at("Y"), "Y");
    if (j.contains("Z")) c.Z = pose_from(j.at("Z"), "Z");
    if (j.contains("method")) {
      if (!j.at("method").is_string()) throw KeyError{"method", "expected a string"};
      c.method = j.at("method").get<std::string>();
    }
    if (j.contains("samples")) c.samples = static_cast<int>(num(j.at("samples"), "samples"));
    if (j.contains("samples_total")) c.samples_total = static_cast<int>(num(j.at("samples_total"), "samples_total"));
    if (j.contains("outliers")) {
      const json& o = j.at("outliers");
      if (!o.is_array()) throw KeyError{"outliers", "expected an array"};
      for (const json& v : o) c.outliers.push_back(static_cast<int>(num(v, "outliers")));
    }
    if (j.contains("residual_rms")) {
      const json& r = j.at("residual_rms");
      if (!r.is_object() || !r.contains("rotation_deg") || !r.contains("translation_mm"))
        throw KeyError{"residual_rms", "expected {rotation_deg, translation_mm}"};
      c.rms_rot_deg = num(r.at("rotation_deg"), "residual_rms.rotation_deg");
      c.rms_mm = num(r.at("translation_mm"), "residual_rms.translation_mm");
      c.has_rms = true;
    }
    if (j.contains("std")) {
      const json& s = j.at("std");
      if (!s.is_object()) throw KeyError{"std", "expected an object"};
      if (s.contains("X")) c.std_X = std_from(s.at("X"), "std.X");
      if (s.contains("Y")) c.std_Y = std_from(s.at("Y"), "std.Y");
      if (s.contains("Z")) c.std_Z = std_from(s.at("Z"), "std.Z");
    }
    if (j.contains("solve_time_us"))
      c.solve_time_us = static_cast<std::int64_t>(num(j.at("solve_time_us"), "solve_time_us"));
    if (j.contains("date")) {
      if (!j.at("date").is_string()) throw KeyError{"date", "expected an ISO-8601 UTC string"};
      c.date = j.at("date").get<std::string>();
    }
    if (j.contains("converged") && j.at("converged").is_boolean()) c.converged = j.at("converged").get<bool>();
    if (j.contains("iterations")) c.iterations = static_cast<int>(num(j.at("iterations"), "iterations"));
    if (j.contains("gradient_norm")) c.gradient_norm = num(j.at("gradient_norm"), "gradient_norm");
    if (j.contains("variance_factor")) c.variance_factor = num(j.at("variance_factor"), "variance_factor");
    if (j.contains("noise_rot_deg")) c.noise_rot_deg = num(j.at("noise_rot_deg"), "noise_rot_deg");
    if (j.contains("noise_mm")) c.noise_mm = num(j.at("noise_mm"), "noise_mm");
    if (j.contains("residuals")) {
      const json& a = j.at("residuals");
      if (!a.is_array()) throw KeyError{"residuals", "expected an array"};
      for (const json& r : a) {
        if (!r.is_object()) throw KeyError{"residuals", "expected objects"};
        CalibFile::Residual x;
        x.rot_deg = num(r.value("rotation_deg", json(0.0)), "residuals.rotation_deg");
        x.mm = num(r.value("translation_mm", json(0.0)), "residuals.translation_mm");
        x.outlier = r.value("outlier", false);
        c.residuals.push_back(x);
      }
    }
  } catch (const KeyError& e) {
    return unexpected(name + ": " + e.key + ": " + e.what);
  } catch (const json::exception& e) {
    return unexpected(name + ": " + e.what());
  }
  return c;
}

Expected<CalibFile, std::string> read_calib_json(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return unexpected(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_calib_json(ss.str(), path);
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
