#include "app/hmi/token_gate.hpp"

#include <algorithm>
#include <cstring>

namespace ovicut::hmi {

bool equal_constant_time(std::string_view a, std::string_view b) {
  // Every byte of the longer one is looked at; the difference accumulates.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned diff = a.size() == b.size() ? 0U : 1U;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0);
    const auto y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    diff |= static_cast<unsigned>(x ^ y);
  }
  return diff == 0;
}

TokenGate::Entry& TokenGate::entry(std::string_view address, std::int64_t now_ms) {
  Entry* oldest = &entries_[0];
  for (Entry& e : entries_) {
    if (std::string_view(e.address) == address) return e;
    if (e.last_ms < oldest->last_ms) oldest = &e;
  }
  *oldest = Entry{};
  const std::size_t n = std::min(address.size(), sizeof oldest->address - 1);
  std::memcpy(oldest->address, address.data(), n);
  oldest->last_ms = now_ms;
  return *oldest;
}

TokenVerdict TokenGate::check(std::string_view header, std::string_view address, std::int64_t now_ms,
                              int* retry_after_s) {
  if (token_.empty()) return TokenVerdict::NoToken;
  constexpr std::string_view kBearer = "Bearer ";
  if (header.size() <= kBearer.size() || header.substr(0, kBearer.size()) != kBearer) return TokenVerdict::Missing;
  const std::string_view given = header.substr(kBearer.size());
  std::lock_guard<std::mutex> lock(mu_);
  Entry& e = entry(address, now_ms);
  e.last_ms = now_ms;
  if (now_ms < e.blocked_until_ms) {
    if (retry_after_s) *retry_after_s = static_cast<int>((e.blocked_until_ms - now_ms + 999) / 1000);
    return TokenVerdict::BackedOff;
  }
  if (equal_constant_time(given, token_)) {
    e.failures = 0;
    return TokenVerdict::Ok;
  }
  ++e.failures;
  if (e.failures >= kFreeFailures) {
    std::int64_t wait = kFirstBackoffMs;
    for (int k = kFreeFailures; k < e.failures && wait < kMaxBackoffMs; ++k) wait *= 2;
    e.blocked_until_ms = now_ms + std::min(wait, kMaxBackoffMs);
    if (retry_after_s) *retry_after_s = static_cast<int>((std::min(wait, kMaxBackoffMs) + 999) / 1000);
  }
  return TokenVerdict::Wrong;
}

}  // namespace ovicut::hmi
