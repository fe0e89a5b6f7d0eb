#pragma once
// The scanner link's reply format (docs/scanner-link.md), as pure functions
// on bytes: the 16-byte header and the target-pose payload. ScannerLink reads
// the bytes off its socket and judges them here, so the decoding can be
// tested and fuzzed without a socket (tests/fuzz/fuzz_scanner_link.cpp).
#include <cstddef>
#include <cstdint>
#include <optional>

#include "algo/base/pose.hpp"

namespace ovicut::drivers::scanner_wire {

inline constexpr std::uint32_t kMagic = 0x4353564Fu;  // "OVSC" as read little-endian
inline constexpr std::uint32_t kKindCloud = 1, kKindTarget = 2, kKindError = 3;
inline constexpr std::size_t kHeaderBytes = 16, kPointBytes = 12, kTargetBytes = 16 * sizeof(double);

struct ReplyHeader {
  std::uint32_t magic = 0, seq = 0, kind = 0, length = 0;
};

ReplyHeader decode_header(const unsigned char* h);  // kHeaderBytes bytes

// What a header means for the request that is out (seq, SCAN or TARGET).
enum class Verdict : std::uint8_t {
  Cloud,     // a cloud of length / kPointBytes points follows
  Target,    // kTargetBytes of pose follow
  Error,     // length bytes of error text follow; the connection is kept
  Protocol,  // bad magic, seq, kind or length: the connection is reset
};
Verdict judge(const ReplyHeader& h, std::uint32_t seq, bool scan);

// The 4x4 row-major float64 matrix of a target reply (kTargetBytes bytes,
// little-endian): the pose, or nullopt when it is not a rigid transform
// (bottom row not 0 0 0 1, R not orthonormal within 1e-4, det <= 0, not finite).
std::optional<Pose> decode_target(const unsigned char* payload);

}  // namespace ovicut::drivers::scanner_wire
