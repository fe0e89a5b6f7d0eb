#pragma once
// The one error of every file reader and writer in app/: a whole line that
// names the place, "FILE:LINE: what" for text, "FILE: byte N: what" for
// binary data, "FILE: KEY: what" where a key has no line, "PATH: what (OS
// reason)" for the file system. Values, never exceptions.
#include <ostream>
#include <string>

namespace ovicut::app {

struct FileError {
  std::string what;
};

// For messages and test output: the line itself.
inline std::ostream& operator<<(std::ostream& os, const FileError& e) { return os << e.what; }

}  // namespace ovicut::app
