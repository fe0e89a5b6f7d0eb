#pragma once
// The page's files (app/hmi/assets/), compiled into the binary by
// embed_assets.cmake: the HMI needs no file on disk, no CDN, no internet.
#include <cstddef>
#include <string_view>

namespace ovicut::hmi {

struct HmiAsset {
  const char* path;  // "/index.html"
  const char* mime;
  const unsigned char* data;
  std::size_t size;
};

// nullptr when there is no such asset.
const HmiAsset* find_hmi_asset(std::string_view path);

}  // namespace ovicut::hmi
