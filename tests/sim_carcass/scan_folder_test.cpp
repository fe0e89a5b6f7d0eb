// The scan folder: poses.csv and the clouds read back identical (our own
// small PLY / xyz parser here, independent of the planner's readers), and
// the folder is replaced atomically.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/carcass/carcass_model.hpp"
#include "sim/scanner/scan_folder_writer.hpp"
#include "sim/scanner/scan_pose_design.hpp"

namespace {
using namespace ovicut;
using namespace ovicut::sim;
namespace fs = std::filesystem;

fs::path temp_root() {
  const fs::path p = fs::temp_directory_path() / ("ovicut_scan_folder_test_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Parses a PLY with one vertex element of float x y z (ascii or binary LE).
std::vector<cloud::Point> read_ply(const fs::path& p) {
  const std::string s = slurp(p);
  const auto end = s.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  std::istringstream head(s.substr(0, end));
  std::string line, format;
  std::size_t n = 0;
  std::vector<std::string> props;
  std::getline(head, line);
  EXPECT_EQ(line, "ply");
  while (std::getline(head, line)) {
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if (w == "format")
      ls >> format;
    else if (w == "element") {
      std::string e;
      ls >> e >> n;
      EXPECT_EQ(e, "vertex");
    } else if (w == "property") {
      std::string t, name;
      ls >> t >> name;
      EXPECT_EQ(t, "float");
      props.push_back(name);
    }
  }
  EXPECT_EQ(props, (std::vector<std::string>{"x", "y", "z"}));
  std::vector<cloud::Point> pts(n);
  const std::size_t body = end + std::strlen("end_header\n");
  if (format == "binary_little_endian") {
    EXPECT_EQ(s.size() - body, n * 12);
    for (std::size_t i = 0; i < n; ++i) std::memcpy(pts[i].data(), s.data() + body + 12 * i, 12);
  } else {
    EXPECT_EQ(format, "ascii");
    std::istringstream in(s.substr(body));
    for (auto& q : pts) in >> q.x() >> q.y() >> q.z();
    EXPECT_FALSE(in.fail());
  }
  return pts;
}

std::vector<cloud::Point> read_xyz(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::vector<cloud::Point> pts;
  cloud::Point q;
  while (in >> q.x() >> q.y() >> q.z()) pts.push_back(q);
  return pts;
}

struct Written {
  ScanSet set;
  Written() {
    auto cfg = sim_test_config();
    cfg.scan.poses.resize(4);  // enough to check the format
    EXPECT_TRUE(simulate_scans(cfg, CarcassModel::random(8), 8, set));
  }
};

void expect_same(const ScanSet& set, const fs::path& dir, ScanFileFormat f) {
  // poses.csv: comment header, then name + 16 numbers, round-trip exact
  std::istringstream csv(slurp(dir / "poses.csv"));
  std::string line;
  std::size_t i = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    ASSERT_LT(i, set.clouds.size());
    std::istringstream ls(line);
    std::string name, num;
    std::getline(ls, name, ',');
    EXPECT_EQ(name, scan_file_name(set.names[i], f));
    Mat4 m;
    for (int k = 0; k < 16; ++k) {
      ASSERT_TRUE(std::getline(ls, num, ','));
      m(k / 4, k % 4) = std::stod(num);
    }
    EXPECT_FALSE(std::getline(ls, num, ','));
    EXPECT_EQ(m, set.flange[i].matrix());
    const auto pts = f == ScanFileFormat::Xyz ? read_xyz(dir / name) : read_ply(dir / name);
    ASSERT_EQ(pts.size(), set.clouds[i].size());
    for (std::size_t k = 0; k < pts.size(); ++k) ASSERT_EQ(pts[k], set.clouds[i][k]) << name << " point " << k;
    ++i;
  }
  EXPECT_EQ(i, set.clouds.size());
}

TEST(ScanFolder, EveryFormatReadsBackIdentical) {
  Written w;
  const fs::path root = temp_root();
  for (auto f : {ScanFileFormat::PlyBinary, ScanFileFormat::PlyAscii, ScanFileFormat::Xyz}) {
    const fs::path dir = root / ("scans" + std::to_string(static_cast<int>(f)));
    ASSERT_TRUE(write_scan_folder(dir.string(), w.set, f));
    expect_same(w.set, dir, f);
  }
  fs::remove_all(root);
}

TEST(ScanFolder, ReplacesAnOldFolderAndLeavesNoTemporaries) {
  Written w;
  const fs::path root = temp_root(), dir = root / "scans";
  fs::create_directories(dir);
  std::ofstream(dir / "stale.txt") << "old";
  ASSERT_TRUE(write_scan_folder(dir.string(), w.set, ScanFileFormat::PlyBinary));
  EXPECT_FALSE(fs::exists(dir / "stale.txt"));
  expect_same(w.set, dir, ScanFileFormat::PlyBinary);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(root)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "scans");
  }
  EXPECT_EQ(entries, 1u);
  fs::remove_all(root);
}

TEST(ScanFolder, FailureLeavesTheOldFolderAndNamesThePath) {
  Written w;
  const fs::path root = temp_root(), dir = root / "scans";
  ASSERT_TRUE(write_scan_folder(dir.string(), w.set, ScanFileFormat::PlyBinary));
  // a scan name that cannot be a file makes the write fail half-way
  ScanSet bad = w.set;
  bad.names[2] = "no/such/dir/x";
  auto r = write_scan_folder(dir.string(), bad, ScanFileFormat::PlyBinary);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no/such/dir/x.ply"), std::string::npos) << r.error();
  expect_same(w.set, dir, ScanFileFormat::PlyBinary);  // the old folder is intact
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(root)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1u);
  // an unwritable place
  auto r2 = write_scan_folder("/proc/ovicut_no/scans", w.set, ScanFileFormat::PlyBinary);
  ASSERT_FALSE(r2);
  EXPECT_NE(r2.error().find("/proc/ovicut_no"), std::string::npos) << r2.error();
  fs::remove_all(root);
}

}  // namespace
