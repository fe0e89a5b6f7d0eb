// libFuzzer target: the .xyz scan parser (app/scanning/ply_parse.hpp).
// Any input is refused with a message or yields at most the capacity's
// points, every one finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "app/scanning/ply_parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kCap = 4096;
  static ovicut::cloud::PointCloud cloud(kCap);
  std::string err;
  const std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  if (!ovicut::app::parse_xyz(bytes, "fuzz.xyz", kCap, cloud, err)) {
    if (err.empty()) std::abort();  // a refusal always says why
    return 0;
  }
  if (cloud.size() > kCap || cloud.capacity() != kCap) std::abort();
  for (const auto& p : cloud.points())
    if (!p.allFinite()) std::abort();
  return 0;
}
