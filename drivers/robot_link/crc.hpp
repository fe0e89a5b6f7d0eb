#pragma once
// Checksums of the robot link (docs/robot-link.md).
// - crc8: CRC-8/AUTOSAR (poly 0x2F, init 0xFF, xorout 0xFF; check("123456789")
//   = 0xDF), the AUTOSAR E2E profile's frame check: Hamming distance 4 over
//   the 72 bits it covers (all 1-, 2- and 3-bit errors are caught).
// - crc32: CRC-32/ISO-HDLC (the zlib/Ethernet one; check = 0xCBF43926), over
//   whole messages (a cut path, a flange pose). crc32_update chains calls:
//   crc = crc32_update(crc32_init(), a, n); ...; crc32_final(crc).
// Table-free bitwise loops: no static tables to initialise, no allocation.
#include <cstddef>
#include <cstdint>

namespace ovicut::drivers::link {

[[nodiscard]] std::uint8_t crc8(const std::uint8_t* data, std::size_t n);

constexpr std::uint32_t crc32_init() { return 0xFFFFFFFFu; }
[[nodiscard]] std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t n);
constexpr std::uint32_t crc32_final(std::uint32_t crc) { return crc ^ 0xFFFFFFFFu; }
[[nodiscard]] inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  return crc32_final(crc32_update(crc32_init(), data, n));
}

}  // namespace ovicut::drivers::link
