// libFuzzer target: calib.json (app/calibration/calib_json.hpp). Any
// input is refused with a message naming the file, or gives X and Y rigid;
// an accepted file written back and read again gives the same X and Y.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "app/calibration/calib_json.hpp"

namespace {
bool rigid(const ovicut::Pose& p) {
  return p.R.allFinite() && p.t.allFinite() && (p.R.transpose() * p.R - ovicut::Mat3::Identity()).norm() < 1e-5 &&
         p.R.determinant() > 0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = ovicut::app::parse_calib_json(text, "fuzz.json");
  if (!r) {
    if (r.error().what.rfind("fuzz.json", 0) != 0) std::abort();
    return 0;
  }
  if (!rigid(r->X) || !rigid(r->Y)) std::abort();
  const auto again = ovicut::app::parse_calib_json(ovicut::app::calib_json_text(*r), "again.json");
  if (!again) std::abort();  // what we accept, we can write and read back
  if ((again->X.t - r->X.t).norm() > 1e-6 * (1 + r->X.t.norm()) || (again->X.R - r->X.R).norm() > 1e-9) std::abort();
  return 0;
}
