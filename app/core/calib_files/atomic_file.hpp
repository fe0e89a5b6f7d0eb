#pragma once
// Writing a file so that readers see the old file or the whole new one, never
// a half-written one: a temporary file in the same folder, fsync, rename,
// then fsync of the folder.
#include <string>
#include <string_view>

#include "algo/base/expected.hpp"

namespace ovicut::app {

// Error text: "PATH: what" (the OS reason included).
Expected<void, std::string> write_file_atomically(const std::string& path, std::string_view content);

}  // namespace ovicut::app
