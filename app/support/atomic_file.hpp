#pragma once
// Writing a file so that readers see the old file or the whole new one, never
// a half-written one: a temporary file in the same folder, fsync, rename,
// then fsync of the folder.
#include <string>
#include <string_view>

#include "algo/base/expected.hpp"
#include "app/support/file_error.hpp"

namespace ovicut::app {

// The one atomic writer of app/ (calib.json, plan files, reports). On
// failure nothing is left at PATH but the old file, and the temporary is
// removed. Error: "PATH: what: OS reason".
Expected<void, FileError> write_file_atomically(const std::string& path, std::string_view content);

}  // namespace ovicut::app
