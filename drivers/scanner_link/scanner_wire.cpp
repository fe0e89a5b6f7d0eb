#include "drivers/scanner_link/scanner_wire.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace ovicut::drivers::scanner_wire {
namespace {
static_assert(std::endian::native == std::endian::little, "the scanner link is little-endian on the wire");

std::uint32_t u32_at(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
}  // namespace

ReplyHeader decode_header(const unsigned char* h) { return {u32_at(h), u32_at(h + 4), u32_at(h + 8), u32_at(h + 12)}; }

Verdict judge(const ReplyHeader& h, std::uint32_t seq, bool scan) {
  if (h.magic != kMagic || h.seq != seq) return Verdict::Protocol;
  if (h.kind == kKindError) return Verdict::Error;
  if (scan) return h.kind == kKindCloud && h.length % kPointBytes == 0 ? Verdict::Cloud : Verdict::Protocol;
  return h.kind == kKindTarget && h.length == kTargetBytes ? Verdict::Target : Verdict::Protocol;
}

std::optional<Pose> decode_target(const unsigned char* payload) {
  double m[16];
  std::memcpy(m, payload, sizeof m);
  Mat4 M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[r * 4 + c];
  if (!M.allFinite()) return std::nullopt;
  const Pose P = Pose::from_matrix(M);
  const bool rigid = std::abs(M(3, 0)) + std::abs(M(3, 1)) + std::abs(M(3, 2)) < 1e-9 &&
                     std::abs(M(3, 3) - 1.0) < 1e-9 && (P.R * P.R.transpose() - Mat3::Identity()).norm() < 1e-4 &&
                     P.R.determinant() > 0;
  if (!rigid) return std::nullopt;
  return P;
}

}  // namespace ovicut::drivers::scanner_wire
