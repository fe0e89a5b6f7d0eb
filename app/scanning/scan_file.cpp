#include "app/scanning/scan_file.hpp"

#include "app/scanning/ply_parse.hpp"
#include "app/support/read_file.hpp"

namespace ovicut::app {

void ScanReader::reserve(std::size_t max_points) {
  max_points_ = max_points;
  cloud_.reserve(max_points);
  bytes_.reserve(max_points * 16 + 4096);
}

Expected<std::size_t, FileError> ScanReader::read(const std::string& path, const std::string& shown) {
  const auto ext_at = path.find_last_of('.');
  const std::string ext = ext_at == std::string::npos ? "" : path.substr(ext_at + 1);
  const bool ply = ext == "ply" || ext == "PLY";
  if (!ply && ext != "xyz" && ext != "XYZ")
    return unexpected(FileError{shown + ":1: unsupported format: expected .ply or .xyz"});
  auto r = read_file_bytes(path, bytes_);
  if (!r) return unexpected(FileError{r.error().what});
  return parse(std::span<const char>(bytes_.data(), bytes_.size()), shown, ply);
}

Expected<std::size_t, FileError> ScanReader::parse(std::span<const char> bytes, const std::string& shown, bool ply) {
  cloud_.clear();
  std::string err;
  const bool ok =
      ply ? parse_ply(bytes, shown, max_points_, cloud_, err) : parse_xyz(bytes, shown, max_points_, cloud_, err);
  if (!ok) return unexpected(FileError{err});
  return cloud_.size();
}

}  // namespace ovicut::app
