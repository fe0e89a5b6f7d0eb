// libFuzzer target: the scanner link's replies (drivers/scanner_link/scanner_wire.hpp,
// docs/scanner-link.md). Byte 0 picks the request (SCAN or TARGET, seq 7);
// the rest is what the bridge sent: a header, then the payload. The judged
// verdict must be consistent with the header, and a target pose accepted
// must be a rigid transform.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "drivers/scanner_link/scanner_wire.hpp"

namespace wire = ovicut::drivers::scanner_wire;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 + wire::kHeaderBytes) return 0;
  const bool scan = (data[0] & 1) != 0;
  const wire::ReplyHeader h = wire::decode_header(data + 1);
  const std::uint8_t* payload = data + 1 + wire::kHeaderBytes;
  const std::size_t have = size - 1 - wire::kHeaderBytes;
  switch (wire::judge(h, 7, scan)) {
    case wire::Verdict::Protocol:
      return 0;
    case wire::Verdict::Error:
      if (h.kind != wire::kKindError) std::abort();
      return 0;
    case wire::Verdict::Cloud: {
      if (!scan || h.length % wire::kPointBytes != 0) std::abort();
      float xyz[3];  // the points are copied as they come (NaN included: the cloud filters judge them)
      for (std::size_t k = 0; k + wire::kPointBytes <= std::min<std::size_t>(have, h.length); k += wire::kPointBytes)
        std::memcpy(xyz, payload + k, sizeof xyz);
      return 0;
    }
    case wire::Verdict::Target: {
      if (scan || h.length != wire::kTargetBytes) std::abort();
      if (have < wire::kTargetBytes) return 0;  // the socket would wait for the rest
      const auto pose = wire::decode_target(payload);
      if (pose &&
          (!pose->R.allFinite() || !pose->t.allFinite() ||
           (pose->R * pose->R.transpose() - ovicut::Mat3::Identity()).norm() > 1e-4 || pose->R.determinant() <= 0))
        std::abort();
      return 0;
    }
  }
  std::abort();
}
