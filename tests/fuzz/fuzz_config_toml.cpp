// libFuzzer target: the cell configuration loader (config/loader.hpp). Any
// input is a CellConfig or a ConfigError whose message starts with
// "FILE:LINE: "; nothing else may escape (no other exception, no crash).
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "config/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)ovicut::config::load_string(text, "fuzz.toml");
  } catch (const ovicut::config::ConfigError& e) {
    const std::string_view what = e.what();
    if (what.rfind("fuzz.toml:", 0) != 0) std::abort();
  }
  return 0;
}
