#include "drivers/robot_link/crc.hpp"

namespace ovicut::drivers::link {

std::uint8_t crc8(const std::uint8_t* data, std::size_t n) {
  std::uint8_t c = 0xFF;
  for (std::size_t i = 0; i < n; ++i) {
    c = static_cast<std::uint8_t>(c ^ data[i]);
    for (int b = 0; b < 8; ++b) c = static_cast<std::uint8_t>((c & 0x80u) ? ((c << 1) ^ 0x2Fu) : (c << 1));
  }
  return static_cast<std::uint8_t>(c ^ 0xFFu);
}

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 1u) ? ((crc >> 1) ^ 0xEDB88320u) : (crc >> 1);
  }
  return crc;
}

}  // namespace ovicut::drivers::link
