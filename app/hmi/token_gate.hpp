#pragma once
// TokenGate: who may send a command to the cell through the HMI
// (docs/hmi.md). A request carries `Authorization: Bearer TOKEN`; the token is
// compared in constant time (no early exit on the first differing byte, the
// length folded in). After 3 wrong tokens in a row from one address, that
// address is refused without looking at its token for 1 s, doubling with each
// further failure up to 30 s: guessing a 16-character token becomes hopeless,
// and an operator who mistyped waits a second. A correct token resets the
// count. Thread-safe (the server's worker threads share one gate).
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace ovicut::hmi {

enum class TokenVerdict {
  Ok,         // the token matches
  NoToken,    // the HMI has no token configured: read-only
  Missing,    // no Authorization header (or not "Bearer ..."): not counted as a guess
  Wrong,      // a wrong token (counted)
  BackedOff,  // too many wrong tokens from this address: wait retry_after_s
};

class TokenGate {
 public:
  explicit TokenGate(std::string token) : token_(std::move(token)) {}

  // header: the Authorization header's value ("" when absent); address: the
  // client's IP; now_ms: a monotonic clock.
  TokenVerdict check(std::string_view header, std::string_view address, std::int64_t now_ms, int* retry_after_s);

  [[nodiscard]] bool has_token() const { return !token_.empty(); }

  static constexpr int kFreeFailures = 3;
  static constexpr std::int64_t kFirstBackoffMs = 1000;
  static constexpr std::int64_t kMaxBackoffMs = 30000;

 private:
  struct Entry {
    char address[48] = {};
    int failures = 0;
    std::int64_t blocked_until_ms = 0;
    std::int64_t last_ms = 0;
  };
  static constexpr int kEntries = 64;  // the least recently seen address makes room
  Entry& entry(std::string_view address, std::int64_t now_ms);

  std::string token_;
  std::mutex mu_;
  Entry entries_[kEntries];
};

// Constant-time equality of two byte strings (time depends on the lengths only).
bool equal_constant_time(std::string_view a, std::string_view b);

}  // namespace ovicut::hmi
