#pragma once
// TablePlan<N>: the addresses one Modbus table contributes to the process
// image, grouped at start-up into runs of consecutive addresses so that the
// exchange needs one request per run (the default map: one per table).
// Built once (may sort); find() and runs() are allocation-free. An address
// that is not in the plan has no position: find() says so, and the exchange
// resolves every signal's position at start-up, refusing an unknown one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace ovicut::drivers {

struct TableRun {
  std::uint16_t start = 0;   // first address
  std::uint16_t count = 0;   // consecutive addresses
  std::uint16_t offset = 0;  // position of `start` in the exchange buffer
};

template <std::size_t N>
class TablePlan {
 public:
  // False (and the plan refuses to build) when more than N addresses are added.
  bool add(std::uint16_t address) {
    if (n_ == N) {
      overflow_ = true;
      return false;
    }
    addr_[n_++] = address;
    return true;
  }
  // Sorts, removes duplicates, forms runs. Returns false when two signals
  // share an address and `unique` is asked (two coils on one address).
  bool build(bool unique) {
    if (overflow_) return false;
    std::array<std::uint16_t, N> s{};  // insertion sort, dropping duplicates (N is small)
    std::size_t m = 0;
    bool dup = false;
    for (std::size_t k = 0; k < n_; ++k) {
      const std::uint16_t a = addr_[k];
      std::size_t j = 0;
      while (j < m && s[j] < a) ++j;
      if (j < m && s[j] == a) {
        dup = true;
        continue;
      }
      for (std::size_t q = m; q > j; --q) s[q] = s[q - 1];
      s[j] = a;
      ++m;
    }
    if (unique && dup) return false;
    sorted_ = s;
    m_ = m;
    runs_n_ = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (runs_n_ > 0 && runs_[runs_n_ - 1].start + runs_[runs_n_ - 1].count == sorted_[i]) {
        ++runs_[runs_n_ - 1].count;
      } else {
        runs_[runs_n_++] = TableRun{sorted_[i], 1, static_cast<std::uint16_t>(i)};
      }
    }
    return true;
  }
  // Position of an address in the exchange buffer (addresses are unique
  // after build); nullopt for an address the plan does not hold.
  [[nodiscard]] std::optional<std::size_t> find(std::uint16_t address) const {
    for (std::size_t i = 0; i < m_; ++i)
      if (sorted_[i] == address) return i;
    return std::nullopt;
  }
  [[nodiscard]] std::size_t size() const { return m_; }
  [[nodiscard]] std::size_t run_count() const { return runs_n_; }
  [[nodiscard]] const TableRun& run(std::size_t i) const { return runs_[i]; }

 private:
  std::array<std::uint16_t, N> addr_{};
  std::array<std::uint16_t, N> sorted_{};
  std::size_t n_ = 0, m_ = 0;
  bool overflow_ = false;
  std::array<TableRun, N> runs_{};
  std::size_t runs_n_ = 0;
};

}  // namespace ovicut::drivers
