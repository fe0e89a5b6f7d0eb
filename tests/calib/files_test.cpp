// The sample file reader (every refusal with its line), calib.json round
// trip and atomic write, the validity check, the SVG.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/calibration/calib_json.hpp"
#include "app/calibration/residual_svg.hpp"
#include "app/calibration/sample_file.hpp"

namespace ovicut::app {
namespace {

const char* kIdent = "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1";

std::string line3(const std::string& a, const std::string& b, const std::string& c) {
  return a + "," + b + "," + c + "\n";
}
std::string ident_line() { return line3(kIdent, kIdent, kIdent); }

// A file of `good` good lines with `bad` at (1-based data) position `at`
// after two comment lines; returns the text and sets `line` to bad's line.
std::string file_with(const std::string& bad, int& line) {
  std::string t = "# comment\n\n";
  for (int i = 0; i < 3; ++i) t += ident_line();
  line = 6;
  t += bad;
  for (int i = 0; i < 8; ++i) t += ident_line();
  return t;
}

std::string refused(const std::string& text, std::size_t min = 1) {
  auto set = std::make_unique<calib::SampleSet>();
  auto r = parse_sample_text(text, "s.csv", min, calib::kMaxSamples, "method robust", *set);
  return r ? std::string() : r.error();
}

TEST(CalibFiles, GoodFileIsRead) {
  auto set = std::make_unique<calib::SampleSet>();
  int line = 0;
  const std::string rot = "0.99999,0.0001,0,5, -0.0001,1,0,6, 0,0,1.0002,7, 0,0,0,1";  // re-orthonormalised
  auto r = parse_sample_text(file_with(line3(rot, kIdent, kIdent), line), "s.csv", 10, 512, "x", *set);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(set->size(), 12u);
  const Pose& A = (*set)[3].A;
  EXPECT_NEAR((A.R.transpose() * A.R - Mat3::Identity()).norm(), 0, 1e-14);
  EXPECT_NEAR(A.R.determinant(), 1, 1e-14);
  EXPECT_EQ(A.t, Vec3(5, 6, 7));
}

TEST(CalibFiles, EveryMalformedCaseIsRefusedWithItsLine) {
  struct Case {
    std::string line, what;
  };
  const std::string I = kIdent;
  const std::vector<Case> cases = {
      {I + "," + I + "\n", "expected 48"},
      {I + "," + I + "," + I + ",1\n", "found 49"},
      {line3(I, I, "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,abc"), "not a number"},
      {line3(I, I, "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1x"), "not a number"},
      {line3(I, "1,0,0,nan,0,1,0,0,0,0,1,0,0,0,0,1", I), "not finite"},
      {line3("1,0,0,inf,0,1,0,0,0,0,1,0,0,0,0,1", I, I), "not finite"},
      {line3(I, "1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1", I), "B: last row"},
      {line3(I, I, "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,2"), "C: last row"},
      {line3("1,0.01,0,0,0,1,0,0,0,0,1,0,0,0,0,1", I, I), "A: rotation is not orthonormal"},
      {line3(I, "1,0,0,0,0,1,0,0,0,0,-1,0,0,0,0,1", I), "B: rotation determinant"},
      {line3(I, I, "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0"), "found 47"},
      {line3(I, I, "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,"), "field 48 is empty"},
  };
  for (const Case& c : cases) {
    int line = 0;
    const std::string err = refused(file_with(c.line, line));
    EXPECT_EQ(err.rfind("s.csv:" + std::to_string(line) + ": ", 0), 0u) << err;
    EXPECT_NE(err.find(c.what), std::string::npos) << "want '" << c.what << "' in: " << err;
  }
}

TEST(CalibFiles, TooFewAndTooManySamplesAreRefused) {
  std::string t = "# three\n";
  for (int i = 0; i < 3; ++i) t += ident_line();
  const std::string err = refused(t, 10);
  EXPECT_EQ(err, "s.csv:4: 3 samples: method robust needs at least 10");
  std::string big;
  for (int i = 0; i < 6; ++i) big += ident_line();
  auto set = std::make_unique<calib::SampleSet>();
  auto r = parse_sample_text(big, "b.csv", 1, 5, "x", *set);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "b.csv:6: more than 5 samples");
  auto r2 = read_sample_file("/nonexistent/x.csv", 1, 5, "x", *set);
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.error().rfind("/nonexistent/x.csv: cannot read", 0), 0u);
}

CalibFile sample_calib() {
  CalibFile c;
  c.method = "robust";
  c.X = Pose{Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix(), Vec3(1, 2, 120)};
  c.Y = Pose{Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix(), Vec3(2700, 0, 0)};
  c.Z = Pose{Mat3::Identity(), Vec3(0, 0, 150)};
  c.samples = 48;
  c.samples_total = 50;
  c.outliers = {3, 17};
  c.rms_rot_deg = 0.05;
  c.rms_mm = 0.08;
  c.has_rms = true;
  c.std_X.rot_deg = Vec3(0.01, 0.02, 0.03);
  c.std_Z.trans_mm = Vec3(0.1, 0.2, 0.3);
  c.solve_time_us = 412;
  c.date = "2026-12-13T10:00:00Z";
  c.converged = true;
  c.iterations = 9;
  c.residuals = {{0.1, 0.2, false}, {5.0, 40.0, true}};
  return c;
}

TEST(CalibFiles, CalibJsonRoundTripAndAtomicWrite) {
  const auto dir = std::filesystem::temp_directory_path() / ("ovicut_calib_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "calib.json").string();
  const CalibFile c = sample_calib();
  ASSERT_TRUE(write_calib_json(path, c));
  // Nothing but the result is left in the folder.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  auto r = read_calib_json(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_LT((r->X.matrix() - c.X.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r->Y.matrix() - c.Y.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r->outliers, c.outliers);
  EXPECT_EQ(r->samples, 48);
  EXPECT_EQ(r->date, c.date);
  EXPECT_DOUBLE_EQ(r->rms_mm, 0.08);
  EXPECT_DOUBLE_EQ(r->std_Z.trans_mm(2), 0.3);
  ASSERT_EQ(r->residuals.size(), 2u);
  EXPECT_TRUE(r->residuals[1].outlier);
  // The spec's keys are there, under the spec's names.
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  for (const char* k : {"\"method\"", "\"X\"", "\"Y\"", "\"Z\"", "\"samples\"", "\"outliers\"", "\"residual_rms\"",
                        "\"rotation_deg\"", "\"translation_mm\"", "\"std\"", "\"solve_time_us\"", "\"date\""})
    EXPECT_NE(ss.str().find(k), std::string::npos) << k;
  std::filesystem::remove_all(dir);
}

// One reader, one tolerance: every command (`plan`, `run`, `sim`, the cell)
// reads calib.json through parse_calib_json, so this table is what each of
// them accepts and refuses (docs/calibration.md, "calib.json").
struct Borderline {
  const char* name;
  std::string X;     // the X matrix's text; Y is the identity
  const char* want;  // "" accepted, else the start of the error after "c.json:"
};

std::string with_x(const std::string& x) {
  return "{\"X\": " + x + ",\n \"Y\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}";
}

std::string rot_x(double a, int decimals) {
  char buf[400];
  const double c = std::cos(a), s = std::sin(a);
  std::snprintf(buf, sizeof buf, "[[1,0,0,10],[0,%.*f,%.*f,0],[0,%.*f,%.*f,0],[0,0,0,1]]", decimals, c, decimals, -s,
                decimals, s, decimals, c);
  return buf;
}

TEST(CalibFiles, CalibJsonBorderlineTable) {
  const std::vector<Borderline> table = {
      {"exact identity", "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]", ""},
      {"printed with 4 decimals", rot_x(0.3, 4), ""},
      {"printed with 6 decimals", rot_x(0.3, 6), ""},
      {"scale off by 4e-4 (inside 1e-3)", "[[1.0002,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]", ""},
      {"scale off by 2e-3 (outside 1e-3)", "[[1.001,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
       "1: X: rotation is not orthonormal"},
      {"reflection", "[[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]", "1: X: rotation is not orthonormal"},
      {"last row off by 1e-6", "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0.000001,1]]", "1: X: last row is not 0,0,0,1"},
      {"3 x 4", "[[1,0,0,0],[0,1,0,0],[0,0,1,0]]", "1: X: expected a 4 x 4 array"},
      {"string element", "[[1,0,0,\"0\"],[0,1,0,0],[0,0,1,0],[0,0,0,1]]", "1: X: expected a number"},
      {"huge (not finite as double)", "[[1,0,0,1e999],[0,1,0,0],[0,0,1,0],[0,0,0,1]]", "1: not valid JSON"},
  };
  for (const auto& b : table) {
    auto r = parse_calib_json(with_x(b.X), "c.json");
    if (std::string(b.want).empty()) {
      ASSERT_TRUE(r) << b.name << ": " << r.error().what;
      // Re-orthonormalised: the rotation in use is a rotation.
      EXPECT_LT((r->X.R.transpose() * r->X.R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12) << b.name;
      EXPECT_NEAR(r->X.R.determinant(), 1.0, 1e-12) << b.name;
    } else {
      ASSERT_FALSE(r) << b.name;
      EXPECT_EQ(r.error().what.rfind(std::string("c.json:") + b.want, 0), 0u) << b.name << ": " << r.error().what;
    }
  }
}

TEST(CalibFiles, CalibJsonRefusalsNameLineAndKey) {
  EXPECT_EQ(parse_calib_json("{\n \"X\": [1,2\n", "c.json").error().what.rfind("c.json:3: not valid JSON", 0), 0u);
  auto e1 = parse_calib_json("{\"Y\": []}", "c.json");
  ASSERT_FALSE(e1);
  EXPECT_EQ(e1.error().what, "c.json:1: X: missing");
  auto e2 = parse_calib_json(
      "{\"X\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],\n\"Y\": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}",
      "c.json");
  ASSERT_FALSE(e2);
  EXPECT_EQ(e2.error().what, "c.json:2: Y: rotation is not orthonormal with determinant +1");
  auto e3 = parse_calib_json(
      "{\"X\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], \"Y\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],\n"
      "\"samples\": 2.5}",
      "c.json");
  ASSERT_FALSE(e3);
  EXPECT_EQ(e3.error().what, "c.json:2: samples: expected a whole number");
  auto ok = parse_calib_json(
      R"({"X": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "Y": [[1,0,0,5],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "extra": 1})",
      "c.json");
  ASSERT_TRUE(ok) << ok.error().what;
  EXPECT_EQ(ok->Y.t.x(), 5);
  auto missing = read_calib_json("/nonexistent/calib.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().what.rfind("/nonexistent/calib.json: ", 0), 0u) << missing.error().what;
}

TEST(CalibFiles, ValidityCheck) {
  config::CalibrationConfig cfg;  // 30 days, 0.5 deg, 2 mm
  const CalibFile c = sample_calib();
  const auto date = *parse_iso8601_utc(c.date);
  EXPECT_TRUE(check_validity(c, cfg, date + std::chrono::hours(24 * 29)));
  auto old = check_validity(c, cfg, date + std::chrono::hours(24 * 31));
  ASSERT_FALSE(old);
  EXPECT_NE(old.error().find("days old"), std::string::npos);
  CalibFile bad = c;
  bad.rms_rot_deg = 0.6;
  auto b1 = check_validity(bad, cfg, date);
  ASSERT_FALSE(b1);
  EXPECT_NE(b1.error().find("rotation residual"), std::string::npos);
  bad = c;
  bad.rms_mm = 2.5;
  auto b2 = check_validity(bad, cfg, date);
  ASSERT_FALSE(b2);
  EXPECT_NE(b2.error().find("translation residual"), std::string::npos);
  bad = c;
  bad.date = "yesterday";
  EXPECT_FALSE(check_validity(bad, cfg, date));
  EXPECT_FALSE(parse_iso8601_utc("2026-13-01T00:00:00Z"));
  EXPECT_TRUE(parse_iso8601_utc("2026-01-01T00:00:00.25Z"));
  EXPECT_EQ(format_iso8601_utc(date), c.date);
}

TEST(CalibFiles, SvgMarksOutliers) {
  const std::string svg = residual_svg(sample_calib(), "t <1>");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  // two panels x two samples, one outlier in each panel
  std::size_t outl = 0, inl = 0;
  for (std::size_t p = 0; (p = svg.find("class=\"outlier\"", p)) != std::string::npos; ++p) ++outl;
  for (std::size_t p = 0; (p = svg.find("class=\"inlier\"", p)) != std::string::npos; ++p) ++inl;
  EXPECT_EQ(outl, 2u);
  EXPECT_EQ(inl, 2u);
  EXPECT_NE(svg.find("t &lt;1&gt;"), std::string::npos);
}

}  // namespace
}  // namespace ovicut::app
