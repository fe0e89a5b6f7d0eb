#include "app/core/plan_files/atomic_write.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace ovicut::app {

Expected<void, FileError> write_file_atomic(const std::string& path, std::string_view content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return unexpected(FileError{path + ": cannot write: " + std::strerror(errno)});
  std::size_t put = 0;
  while (put < content.size()) {
    const ssize_t w = ::write(fd, content.data() + put, content.size() - put);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return unexpected(FileError{path + ": write failed: " + std::strerror(e)});
    }
    put += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return unexpected(FileError{path + ": write failed: " + std::strerror(e)});
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return unexpected(FileError{path + ": cannot rename into place: " + std::strerror(e)});
  }
  return {};
}

}  // namespace ovicut::app
