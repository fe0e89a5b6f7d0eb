// The scan-file readers (PLY ascii/binary, .xyz), poses.csv and calib.json X/Y.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "app/calibration/calib_json.hpp"
#include "app/scanning/scan_file.hpp"

namespace ovicut::app {
namespace {

std::span<const char> bytes(const std::string& s) { return {s.data(), s.size()}; }

std::string binary_ply(const std::vector<std::array<float, 3>>& pts, bool extra) {
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment test\nelement vertex " + std::to_string(pts.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\n";
  if (extra) h += "property uchar red\nproperty list uchar int idx\nproperty double w\n";
  h += "element face 0\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : pts) {
    h.append(reinterpret_cast<const char*>(p.data()), 12);
    if (extra) {
      h.push_back('\x07');
      h.push_back('\x02');
      const int v[2] = {1, 2};
      h.append(reinterpret_cast<const char*>(v), 8);
      const double w = 3.5;
      h.append(reinterpret_cast<const char*>(&w), 8);
    }
  }
  return h;
}

std::string ascii_ply(const std::vector<std::array<float, 3>>& pts) {
  std::string h = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(pts.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n";
  for (const auto& p : pts) {
    char b[128];
    std::snprintf(b, sizeof b, "%.9g %.9g %.9g 7\n", static_cast<double>(p[0]), static_cast<double>(p[1]),
                  static_cast<double>(p[2]));
    h += b;
  }
  return h;
}

std::string refuse(const std::string& text, bool ply = true, std::size_t cap = 100) {
  ScanReader r;
  r.reserve(cap);
  auto res = r.parse(bytes(text), "scan.ply", ply);
  EXPECT_FALSE(res.has_value()) << text;
  return res ? std::string() : res.error().what;
}

TEST(ScanReader, AsciiAndBinaryGiveIdenticalClouds) {
  std::vector<std::array<float, 3>> pts{{1.5f, -2.25f, 3.125f}, {1000.123f, 0.1f, -7.7f}, {0, 0, 1e-3f}};
  ScanReader a, b, c, x;
  for (auto* r : {&a, &b, &c, &x}) r->reserve(10);
  ASSERT_TRUE(a.parse(bytes(ascii_ply(pts)), "a.ply", true).has_value());
  ASSERT_TRUE(b.parse(bytes(binary_ply(pts, false)), "b.ply", true).has_value());
  ASSERT_TRUE(c.parse(bytes(binary_ply(pts, true)), "c.ply", true).has_value());
  ASSERT_TRUE(x.parse(bytes("# xyz\n1.5 -2.25 3.125\n\n1000.123 0.1 -7.7\n0 0 0.001\n"), "x.xyz", false).has_value());
  ASSERT_EQ(a.cloud().size(), 3u);
  for (auto* r : {&b, &c, &x}) {
    ASSERT_EQ(r->cloud().size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r->cloud()[i], a.cloud()[i]) << i;
  }
}

TEST(ScanReader, DoubleCoordinates) {
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double "
      "z\nend_header\n";
  const double v[3] = {1.25, 2.5, -3.75};
  h.append(reinterpret_cast<const char*>(v), 24);
  ScanReader r;
  r.reserve(4);
  ASSERT_TRUE(r.parse(bytes(h), "d.ply", true).has_value());
  EXPECT_EQ(r.cloud()[0], cloud::Point(1.25f, 2.5f, -3.75f));
}

// Fuzz findings (tests/fuzz/corpus/fuzz_ply, fuzz_xyz: regress_*): an
// element count beyond size_t, and coordinates finite as double but beyond
// float's range (the cloud is float: they would become infinite).
TEST(ScanReader, FuzzFindingsAreRefusedWithTheirPlace) {
  EXPECT_EQ(refuse("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float "
                   "z\nelement face 1333333333333333333333333\nproperty list uchar int i\nend_header\n1 2 3\n"),
            "scan.ply:7: count larger than the data: element face declares 1333333333333333333333333 rows in a file "
            "of 171 bytes");
  EXPECT_EQ(refuse("1 3 4e61\n", false), "scan.ply:1: NaN or infinite coordinate");
  EXPECT_EQ(refuse("1 -3.5e38 4\n", false), "scan.ply:1: NaN or infinite coordinate");
  EXPECT_EQ(refuse("ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double "
                   "z\nend_header\n0 1e300 0\n"),
            "scan.ply:8: NaN or infinite coordinate");
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double "
      "z\nend_header\n";
  const std::size_t data0 = h.size();
  const double v[3] = {1.0, -1e39, 2.0};
  h.append(reinterpret_cast<const char*>(v), 24);
  EXPECT_EQ(refuse(h), "scan.ply: byte " + std::to_string(data0) + ": NaN or infinite coordinate in vertex 0");
  // Float's largest value itself is still a coordinate.
  ScanReader r;
  r.reserve(2);
  ASSERT_TRUE(r.parse(bytes("1 3.4e38 -3.4e38\n"), "ok.xyz", false).has_value());
  EXPECT_EQ(r.cloud()[0].y(), 3.4e38f);
}

TEST(ScanReader, RefusesMalformedFiles) {
  std::vector<std::array<float, 3>> pts{{1, 2, 3}, {4, 5, 6}};
  EXPECT_EQ(refuse("plx\n"), "scan.ply:1: bad header: first line is not \"ply\"");
  EXPECT_NE(refuse("ply\nformat binary_big_endian 1.0\nend_header\n").find("scan.ply:2: unsupported format"),
            std::string::npos);
  EXPECT_NE(refuse("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n")
                .find("scan.ply:3: bad header: vertex has no z property"),
            std::string::npos);
  EXPECT_NE(refuse("ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\nproperty float "
                   "z\nend_header\n0 0 0\n")
                .find("scan.ply:3: bad header: vertex property x must be float or double"),
            std::string::npos);
  EXPECT_NE(refuse("ply\nformat ascii 1.0\nelement vertex 1\nproperty fluffy x\nend_header\n")
                .find("scan.ply:4: bad header: unknown property type"),
            std::string::npos);
  EXPECT_NE(refuse("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n")
                .find("no end_header"),
            std::string::npos);
  EXPECT_NE(refuse("ply\nformat ascii 1.0\nbanana\nend_header\n").find("scan.ply:3: bad header: unknown keyword"),
            std::string::npos);
  // count larger than the data
  std::string asc = ascii_ply(pts);
  asc.replace(asc.find("vertex 2"), 8, "vertex 3");
  EXPECT_NE(refuse(asc).find("scan.ply:11: count larger than the data"), std::string::npos) << refuse(asc);
  std::string bin = binary_ply(pts, false);
  bin.resize(bin.size() - 4);
  const std::string e = refuse(bin);
  EXPECT_NE(e.find("scan.ply: byte " + std::to_string(bin.size()) + ": count larger than the data"), std::string::npos)
      << e;
  // NaN: text names the line, binary the byte
  std::string nan_a = ascii_ply(pts);
  nan_a.replace(nan_a.find("4 5 6"), 5, "4 nan 6");
  EXPECT_EQ(refuse(nan_a), "scan.ply:10: NaN or infinite coordinate");
  std::vector<std::array<float, 3>> bad = pts;
  bad[1][1] = std::numeric_limits<float>::quiet_NaN();
  const std::string nb = binary_ply(bad, false);
  const std::size_t data0 = nb.size() - 24;
  EXPECT_EQ(refuse(nb), "scan.ply: byte " + std::to_string(data0 + 12) + ": NaN or infinite coordinate in vertex 1");
  // bad number, too few values
  std::string bn = ascii_ply(pts);
  bn.replace(bn.find("4 5 6"), 5, "4 5x 6");
  EXPECT_EQ(refuse(bn), "scan.ply:10: bad number \"5x\"");
  // capacity
  EXPECT_NE(refuse(ascii_ply(pts), true, 1).find("scan.ply:3: 2 vertices exceed the capacity of 1"), std::string::npos);
  // .xyz
  EXPECT_EQ(refuse("1 2 3\n1 2\n", false), "scan.ply:2: expected three numbers x y z, found 2");
  EXPECT_EQ(refuse("1 2 inf\n", false), "scan.ply:1: NaN or infinite coordinate");
  EXPECT_EQ(refuse("1 2 3\n4 5 6\n", false, 1), "scan.ply:2: more points than the capacity of 1 per scan");
}

// calib.json has one reader (app/calibration/calib_json.hpp) for `plan`,
// `run`, `sim` and the cell; what `plan` needs of it is X and Y.
TEST(CalibJsonForPlan, ReadsXAndYAndRefusesBadShapes) {
  const std::string ok =
      "{\"method\": \"robust\",\n \"X\": [[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,0,1]],\n"
      " \"Y\": [[-1,0,0,2700],[0,-1,0,0],[0,0,1,0],[0,0,0,1]]}";
  auto r = parse_calib_json(ok, "calib.json");
  ASSERT_TRUE(r.has_value()) << r.error().what;
  EXPECT_EQ(r->X.t, Vec3(1, 2, 3));
  EXPECT_NEAR(r->Y.R(0, 0), -1, 1e-12);
  auto miss = parse_calib_json("{\"X\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}", "calib.json");
  ASSERT_FALSE(miss.has_value());
  EXPECT_EQ(miss.error().what, "calib.json:1: Y: missing");
  auto shape = parse_calib_json("{\n\"X\": [[1,0,0],[0,1,0],[0,0,1]],\n\"Y\": 1}", "calib.json");
  ASSERT_FALSE(shape.has_value());
  EXPECT_EQ(shape.error().what, "calib.json:2: X: expected a 4 x 4 array");
  auto syn = parse_calib_json("{\n\"X\": [1,\n", "c.json");
  ASSERT_FALSE(syn.has_value());
  EXPECT_EQ(syn.error().what.rfind("c.json:3: not valid JSON (byte ", 0), 0u) << syn.error().what;
}

}  // namespace
}  // namespace ovicut::app
