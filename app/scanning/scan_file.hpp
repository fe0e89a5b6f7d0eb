#pragma once
// Reading one scan file (spec interfaces.md "One carcass's scans"): PLY
// (ascii or binary_little_endian; float or double x y z; every other
// property skipped by its declared type, list properties included; other
// elements skipped) or .xyz text (three numbers a line, more columns
// ignored, '#' comments and blank lines allowed). Points are in {S}, mm.
//
// Refused, with one line naming the place: text "FILE:LINE: what", binary
// data "FILE: byte N: what":
//   bad header (no "ply", unknown keyword or type, no x/y/z, x/y/z not float
//   or double), unsupported format (binary_big_endian, unknown extension),
//   a count larger than the data, a NaN or infinite coordinate (one beyond
//   float's range counts as infinite: the cloud is float), a bad
//   number, more points than the capacity.
//
// ScanReader owns its buffers: reserve() sizes them for the capacity; a file
// is read with one read() into the byte buffer (which grows only if a file
// is larger than any before: bounded by the file sizes, the same from
// carcass to carcass) and parsed into the reserved cloud. Both buffers are
// huge-page mappings (algo/cloud/huge_alloc.hpp).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "algo/base/expected.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "app/support/file_error.hpp"

namespace ovicut::app {

class ScanReader {
 public:
  void reserve(std::size_t max_points);
  // Reads `path` (displayed as `shown` in messages). On success the points
  // are in cloud() until the next read.
  Expected<std::size_t, FileError> read(const std::string& path, const std::string& shown);
  // Parses bytes already in memory (tests, and read() itself).
  Expected<std::size_t, FileError> parse(std::span<const char> bytes, const std::string& shown, bool ply);
  [[nodiscard]] std::span<const cloud::Point> cloud() const { return cloud_.points(); }

 private:
  using Bytes = std::vector<char, cloud::HugePageAllocator<char>>;
  Bytes bytes_;
  cloud::PointCloud cloud_;
  std::size_t max_points_ = 0;
};

}  // namespace ovicut::app
