#include "app/scanning/scan_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "app/scanning/ply_parse.hpp"

namespace ovicut::app {

void ScanReader::reserve(std::size_t max_points) {
  max_points_ = max_points;
  cloud_.reserve(max_points);
  bytes_.reserve(max_points * 16 + 4096);
}

namespace {
template <typename Buf>
Expected<std::size_t, FileError> read_into(const std::string& path, Buf& buf) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return unexpected(FileError{path + ": cannot open: " + std::strerror(errno)});
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return unexpected(FileError{path + ": cannot stat: " + std::strerror(errno)});
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  buf.resize(size);
  std::size_t got = 0;
  while (got < size) {
    const ssize_t r = ::read(fd, buf.data() + got, size - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      ::close(fd);
      return unexpected(FileError{path + ": read failed: " + std::strerror(errno)});
    }
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  return size;
}
}  // namespace

Expected<std::size_t, FileError> read_file_bytes(const std::string& path, std::vector<char>& buf) {
  return read_into(path, buf);
}
Expected<std::size_t, FileError> read_file_bytes(const std::string& path,
                                                 std::vector<char, cloud::HugePageAllocator<char>>& buf) {
  return read_into(path, buf);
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
