#pragma once
// How many random cases a statistical test runs. The sanitizer build runs the
// same code 3-10x slower, and CI has a time budget: there a test keeps a
// fraction of its cases (at least one), enough for the sanitizers to see
// every code path; the Release build runs them all.
namespace ovicut::test {

#ifdef OVICUT_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// n in the Release build, n / divisor (at least 1) under the sanitizers.
constexpr int cases(int n, int divisor = 4) {
  if (!kSanitized) return n;
  const int k = n / divisor;
  return k < 1 ? 1 : k;
}

}  // namespace ovicut::test
