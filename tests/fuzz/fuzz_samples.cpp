// libFuzzer target: the calibration sample file parser (--samples,
// app/calibration/sample_file.hpp). Any input is refused with a
// "FILE:N: what" message or gives samples whose poses are rigid.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "app/calibration/sample_file.hpp"

namespace {
bool rigid(const ovicut::Pose& p) {
  return p.R.allFinite() && p.t.allFinite() && (p.R.transpose() * p.R - ovicut::Mat3::Identity()).norm() < 1e-6 &&
         std::abs(p.R.determinant() - 1.0) < 1e-6;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ovicut::calib::SampleSet set;
  const auto r = ovicut::app::parse_sample_text(text, "fuzz.csv", 1, 64, "the fuzzer", set);
  if (!r) {
    if (r.error().rfind("fuzz.csv:", 0) != 0) std::abort();  // FILE:N: what
    return 0;
  }
  if (set.empty() || set.size() > 64) std::abort();
  for (const auto& s : set)
    if (!rigid(s.A) || !rigid(s.B) || !rigid(s.C)) std::abort();
  return 0;
}
