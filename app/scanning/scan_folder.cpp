#include "app/scanning/scan_folder.hpp"

#include <Eigen/SVD>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <string_view>
#include <thread>

#include "algo/cloud/merge.hpp"
#include "algo/cloud/rigid.hpp"

#include "app/support/read_file.hpp"

namespace ovicut::app {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

Expected<std::vector<ScanEntry>, FileError> read_poses(const std::string& dir, std::size_t max_scans) {
  const std::string path = dir + "/poses.csv";
  std::vector<char> buf;
  auto r = read_file_bytes(path, buf);
  if (!r) return unexpected(r.error());
  std::vector<ScanEntry> out;
  std::string_view text(buf.data(), buf.size());
  std::size_t line = 0;
  auto fail = [&](const std::string& what) {
    return unexpected(FileError{path + ":" + std::to_string(line) + ": " + what});
  };
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view ln = trim(text.substr(0, nl));
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line;
    if (ln.empty() || ln.front() == '#') continue;
    std::array<std::string_view, 17> f{};
    std::size_t n = 0;
    while (true) {
      const std::size_t c = ln.find(',');
      if (n == 17) return fail("expected a file name and 16 numbers, found more fields");
      f[n++] = trim(ln.substr(0, c));
      if (c == std::string_view::npos) break;
      ln = ln.substr(c + 1);
    }
    if (n != 17) return fail("expected a file name and 16 numbers, found " + std::to_string(n) + " fields");
    if (f[0].empty()) return fail("empty file name");
    Mat4 M;
    for (int i = 0; i < 16; ++i) {
      const std::string_view s = f[static_cast<std::size_t>(i + 1)];
      double v = 0;
      const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
      if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v))
        return fail("bad number \"" + std::string(s) + "\" in field " + std::to_string(i + 2));
      M(i / 4, i % 4) = v;
    }
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      return fail("the last row of A must be 0 0 0 1");
    Mat3 R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-3 || std::abs(R.determinant() - 1) > 1e-3)
      return fail("the rotation of A is not orthonormal with determinant +1");
    Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R = svd.matrixU() * svd.matrixV().transpose();
    if (out.size() == max_scans) return fail("more scans than the capacity of " + std::to_string(max_scans));
    out.push_back(ScanEntry{std::string(f[0]), Pose{R, M.topRightCorner<3, 1>()}, line});
  }
  if (out.empty()) return unexpected(FileError{path + ":" + std::to_string(line) + ": no scans listed"});
  return out;
}

void ScanMerger::reserve(std::size_t max_points_per_scan, std::size_t max_voxels, float voxel_mm, int threads) {
  threads_ = threads < 2 ? 1 : 2;
  readers_.resize(static_cast<std::size_t>(threads_));
  grids_.resize(static_cast<std::size_t>(threads_));
  for (auto& r : readers_) r.reserve(max_points_per_scan);
  for (auto& g : grids_) g.reserve(max_voxels, voxel_mm);
}

Expected<MergeStats, FileError> ScanMerger::merge(const std::string& dir, const std::vector<ScanEntry>& scans,
                                                  const Pose& X, const Pose& Y, const cloud::CropSet& crop,
                                                  const std::function<void(std::size_t, std::size_t)>& progress) {
  for (auto& g : grids_) g.clear();
  const std::size_t n = scans.size();
  std::vector<std::string> errors(n);  // per scan; the first in scan order is reported
  std::vector<cloud::MergeCounts> counts(static_cast<std::size_t>(threads_));
  std::atomic<std::size_t> done{0};
  auto work = [&](int t) {
    for (std::size_t i = static_cast<std::size_t>(t); i < n; i += static_cast<std::size_t>(threads_)) {
      const ScanEntry& s = scans[i];
      auto r = readers_[static_cast<std::size_t>(t)].read(dir + "/" + s.file, dir + "/" + s.file);
      if (!r) {
        errors[i] = r.error().what;
        return;
      }
      cloud::merge_carcass_scan(Y, s.A, X, crop, readers_[static_cast<std::size_t>(t)].cloud(),
                                grids_[static_cast<std::size_t>(t)], counts[static_cast<std::size_t>(t)]);
      const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (t == 0 && progress) progress(d, n);
    }
  };
  if (threads_ == 2 && n > 1) {
    std::thread other(work, 1);
    work(0);
    other.join();
  } else {
    for (int t = 0; t < threads_; ++t) work(t);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!errors[i].empty()) return unexpected(FileError{errors[i]});
  MergeStats st;
  st.scans = n;
  for (const auto& c : counts) {
    st.points_in += c.in;
    st.cropped += c.cropped;
    st.overflow += c.overflow;
  }
  for (std::size_t t = 1; t < grids_.size(); ++t)
    if (!grids_[0].merge(grids_[t])) ++st.overflow;
  return st;
}

}  // namespace ovicut::app
