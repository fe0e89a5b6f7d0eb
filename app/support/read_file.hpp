#pragma once
// Reads a whole file into a buffer with one open, one fstat and as few
// read()s as the kernel needs: the buffer is resized to the file's size, so
// a reserved buffer (huge pages for scans) grows only past its largest file.
// Error text names the file and the OS reason.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <string>

#include "algo/base/expected.hpp"
#include "app/support/file_error.hpp"

namespace ovicut::app {

template <typename Buf>
Expected<std::size_t, FileError> read_file_bytes(const std::string& path, Buf& buf) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return unexpected(FileError{path + ": cannot open: " + std::strerror(errno)});
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return unexpected(FileError{path + ": cannot stat: " + std::strerror(e)});
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  buf.resize(size);
  std::size_t got = 0;
  while (got < size) {
    const ssize_t r = ::read(fd, buf.data() + got, size - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      const int e = r == 0 ? EIO : errno;
      ::close(fd);
      return unexpected(FileError{path + ": read failed: " + std::strerror(e)});
    }
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  return size;
}

}  // namespace ovicut::app
