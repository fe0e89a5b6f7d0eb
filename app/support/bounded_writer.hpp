#pragma once
// BoundedWriter: appends text into a caller's fixed buffer and never
// allocates, for the formats written from loops that must not (the journal's
// records, the status file's JSON). Anything that does not fit is dropped and
// remembered: ok() is false from then on, and the caller refuses the result.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ovicut::app {

class BoundedWriter {
 public:
  BoundedWriter(char* buffer, std::size_t capacity) : b_(buffer), cap_(capacity) {}

  void put(char c) {
    if (n_ < cap_)
      b_[n_++] = c;
    else
      full_ = true;
  }
  void put(std::string_view s) {
    for (char c : s) put(c);
  }
  // Integers and doubles, shortest round-trip form (std::to_chars).
  template <typename N>
  void num(N v) {
    char tmp[32];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    put(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  void hex_digit(unsigned v) { put("0123456789abcdef"[v & 0xFU]); }
  void hex8(std::uint32_t v) {
    for (int s = 28; s >= 0; s -= 4) hex_digit(v >> s);
  }

  [[nodiscard]] bool ok() const { return !full_; }
  [[nodiscard]] std::size_t size() const { return n_; }

 private:
  char* b_;
  std::size_t cap_;
  std::size_t n_ = 0;
  bool full_ = false;
};

}  // namespace ovicut::app
