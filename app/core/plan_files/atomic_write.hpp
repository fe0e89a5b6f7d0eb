#pragma once
// Writes a whole file atomically: to "PATH.tmp.<pid>" in the same folder,
// fsync, then rename over PATH. On failure nothing is left at PATH (an old
// file there stays as it was) and the temporary is removed.
#include <string>
#include <string_view>

#include "algo/base/expected.hpp"
#include "app/core/scan_files/scan_file.hpp"

namespace ovicut::app {

Expected<void, FileError> write_file_atomic(const std::string& path, std::string_view content);

}  // namespace ovicut::app
