#pragma once
// Section: a strict reader over one TOML table. Every getter requires its key,
// checks type and range, and remembers the key; finish() refuses any key
// nobody asked for. Messages carry the file, the line and the full dotted key.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "algo/base/pose.hpp"

namespace ovicut::config {

class Section {
 public:
  Section(const toml::table& table, std::string path, const std::string& file);

  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  int int32(std::string_view key, int lo, int hi) { return static_cast<int>(integer(key, lo, hi)); }
  std::uint16_t address(std::string_view key) {  // a Modbus table address
    return static_cast<std::uint16_t>(integer(key, 0, 65535));
  }
  double real(std::string_view key, double lo, double hi);
  bool boolean(std::string_view key);
  std::string string(std::string_view key);
  // An optional string: "" when the key is absent or empty.
  std::string optional_string(std::string_view key);
  // Index of the value among `options`; refuses anything else, listing them.
  std::size_t choice(std::string_view key, std::initializer_list<std::string_view> options);
  template <std::size_t N>
  std::array<double, N> reals(std::string_view key, double lo, double hi) {
    std::array<double, N> out{};
    const auto v = real_list(key, lo, hi, N, N);
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  std::vector<double> real_list(std::string_view key, double lo, double hi, std::size_t min_n, std::size_t max_n);
  std::vector<std::int64_t> integer_list(std::string_view key, std::int64_t lo, std::int64_t hi, std::size_t min_n,
                                         std::size_t max_n);
  // An array of arrays of `inner` numbers each (e.g. joint vectors).
  std::vector<std::vector<double>> real_rows(std::string_view key, double lo, double hi, std::size_t inner,
                                             std::size_t max_rows);
  // A pose: { position_mm = [x, y, z], and quaternion = [w, x, y, z] or
  // rpy_deg = [roll, pitch, yaw] } with R = Rz(yaw) Ry(pitch) Rx(roll).
  Pose pose(std::string_view key);
  // The same pose keys read from this section itself, among its other keys
  // (a scan pose entry); the caller finishes the section.
  Pose pose_fields();

  [[nodiscard]] bool has(std::string_view key) const;
  Section table(std::string_view key);
  std::vector<Section> tables(std::string_view key, std::size_t min_n, std::size_t max_n);

  // Refuses any key not in `allowed` before reading: a misspelt section is
  // then reported as unknown rather than as the missing one.
  void refuse_unknown(std::initializer_list<std::string_view> allowed) const;
  // Refuses every key that no getter asked for.
  void finish() const;

  // Throws ConfigError for `key` of this section at the key's line (or the
  // table's line when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  // The same at the line of element `index` of the array `key`.
  [[noreturn]] void fail_element(std::string_view key, std::size_t index, const std::string& what) const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  const toml::node& node(std::string_view key);  // required, marks it seen
  [[nodiscard]] std::string full(std::string_view key) const;
  [[noreturn]] void fail_at(const toml::node* at, std::string_view key, const std::string& what) const;

  const toml::table* table_;
  std::string path_;
  const std::string* file_;
  std::set<std::string, std::less<>> seen_;
};

}  // namespace ovicut::config
