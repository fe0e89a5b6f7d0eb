#pragma once
// The PLY and .xyz parsers behind ScanReader (scan_file.hpp), on bytes in
// memory. On failure they return false and set err to the whole message.
#include <cstddef>
#include <span>
#include <string>

#include "algo/cloud/point_cloud.hpp"

namespace ovicut::app {

bool parse_ply(std::span<const char> bytes, const std::string& name, std::size_t max_points, cloud::PointCloud& out,
               std::string& err);
bool parse_xyz(std::span<const char> bytes, const std::string& name, std::size_t max_points, cloud::PointCloud& out,
               std::string& err);

}  // namespace ovicut::app
