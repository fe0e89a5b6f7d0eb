#include "config/toml_section.hpp"

#include <cmath>
#include <sstream>

#include "config/loader.hpp"

namespace ovicut::config {
namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

Section::Section(const toml::table& table, std::string path, const std::string& file)
    : table_(&table), path_(std::move(path)), file_(&file) {}

std::string Section::full(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

void Section::fail_at(const toml::node* at, std::string_view key, const std::string& what) const {
  std::uint32_t line = 0;
  if (at != nullptr) line = at->source().begin.line;
  if (line == 0) line = table_->source().begin.line;
  if (line == 0) line = 1;
  throw ConfigError(*file_ + ":" + std::to_string(line) + ": " + full(key) + ": " + what);
}

void Section::fail(std::string_view key, const std::string& what) const { fail_at(table_->get(key), key, what); }

void Section::fail_element(std::string_view key, std::size_t index, const std::string& what) const {
  const toml::node* n = table_->get(key);
  const toml::array* a = n != nullptr ? n->as_array() : nullptr;
  const toml::node* e = a != nullptr && index < a->size() ? a->get(index) : nullptr;
  fail_at(e != nullptr ? e : n, key, what);
}

bool Section::has(std::string_view key) const { return table_->get(key) != nullptr; }

const toml::node& Section::node(std::string_view key) {
  const toml::node* n = table_->get(key);
  if (n == nullptr) {
    fail_at(
        nullptr, key,
        path_.empty() ? "missing key (expected it at the top level)" : "missing key (expected it in [" + path_ + "])");
  }
  seen_.emplace(key);
  return *n;
}

std::int64_t Section::integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const toml::node& n = node(key);
  const auto* v = n.as_integer();
  if (v == nullptr) {
    fail_at(&n, key,
            "is " + type_name(n) + " (expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ")");
  }
  const std::int64_t x = v->get();
  if (x < lo || x > hi) {
    fail_at(&n, key,
            std::to_string(x) + " is out of range (expected " + std::to_string(lo) + ".." + std::to_string(hi) + ")");
  }
  return x;
}

double Section::real(std::string_view key, double lo, double hi) {
  const toml::node& n = node(key);
  double x = 0;
  if (const auto* f = n.as_floating_point()) {
    x = f->get();
  } else if (const auto* i = n.as_integer()) {
    x = static_cast<double>(i->get());
  } else {
    fail_at(&n, key, "is " + type_name(n) + " (expected a number in " + fmt(lo) + ".." + fmt(hi) + ")");
  }
  if (!std::isfinite(x) || x < lo || x > hi) {
    fail_at(&n, key, fmt(x) + " is out of range (expected " + fmt(lo) + ".." + fmt(hi) + ")");
  }
  return x;
}

bool Section::boolean(std::string_view key) {
  const toml::node& n = node(key);
  const auto* b = n.as_boolean();
  if (b == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected true or false)");
  return b->get();
}

std::string Section::string(std::string_view key) {
  const toml::node& n = node(key);
  const auto* s = n.as_string();
  if (s == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected a string)");
  if (s->get().empty()) fail_at(&n, key, "is empty (expected a non-empty string)");
  return s->get();
}

std::string Section::optional_string(std::string_view key) {
  if (!has(key)) return {};
  const toml::node& n = node(key);
  const auto* s = n.as_string();
  if (s == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected a string)");
  return s->get();
}

std::size_t Section::choice(std::string_view key, std::initializer_list<std::string_view> options) {
  std::string list;
  for (auto o : options) list += (list.empty() ? "\"" : ", \"") + std::string(o) + "\"";
  const toml::node& n = node(key);
  const auto* s = n.as_string();
  if (s == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected one of " + list + ")");
  std::size_t i = 0;
  for (auto o : options) {
    if (s->get() == o) return i;
    ++i;
  }
  fail_at(&n, key, "\"" + s->get() + "\" is not allowed (expected one of " + list + ")");
}

std::vector<double> Section::real_list(std::string_view key, double lo, double hi, std::size_t min_n,
                                       std::size_t max_n) {
  const toml::node& n = node(key);
  const auto* a = n.as_array();
  const std::string want =
      (min_n == max_n ? std::to_string(min_n) : std::to_string(min_n) + ".." + std::to_string(max_n)) + " numbers in " +
      fmt(lo) + ".." + fmt(hi);
  if (a == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected an array of " + want + ")");
  if (a->size() < min_n || a->size() > max_n) {
    fail_at(&n, key, "has " + std::to_string(a->size()) + " elements (expected " + want + ")");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    double x = 0;
    if (const auto* f = e.as_floating_point()) {
      x = f->get();
    } else if (const auto* k = e.as_integer()) {
      x = static_cast<double>(k->get());
    } else {
      fail_at(&e, key, "element " + std::to_string(i) + " is " + type_name(e) + " (expected " + want + ")");
    }
    if (!std::isfinite(x) || x < lo || x > hi) {
      fail_at(&e, key, "element " + std::to_string(i) + " = " + fmt(x) + " is out of range (expected " + want + ")");
    }
    out.push_back(x);
  }
  return out;
}

std::vector<std::int64_t> Section::integer_list(std::string_view key, std::int64_t lo, std::int64_t hi,
                                                std::size_t min_n, std::size_t max_n) {
  const toml::node& n = node(key);
  const auto* a = n.as_array();
  const std::string want =
      (min_n == max_n ? std::to_string(min_n) : std::to_string(min_n) + ".." + std::to_string(max_n)) +
      " integers in " + std::to_string(lo) + ".." + std::to_string(hi);
  if (a == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected an array of " + want + ")");
  if (a->size() < min_n || a->size() > max_n) {
    fail_at(&n, key, "has " + std::to_string(a->size()) + " elements (expected " + want + ")");
  }
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const auto* k = e.as_integer();
    if (k == nullptr)
      fail_at(&e, key, "element " + std::to_string(i) + " is " + type_name(e) + " (expected " + want + ")");
    if (k->get() < lo || k->get() > hi) {
      fail_at(&e, key,
              "element " + std::to_string(i) + " = " + std::to_string(k->get()) + " is out of range (expected " + want +
                  ")");
    }
    out.push_back(k->get());
  }
  return out;
}

std::vector<std::vector<double>> Section::real_rows(std::string_view key, double lo, double hi, std::size_t inner,
                                                    std::size_t max_rows) {
  const toml::node& n = node(key);
  const auto* a = n.as_array();
  const std::string want = "an array of up to " + std::to_string(max_rows) + " arrays of " + std::to_string(inner) +
                           " numbers in " + fmt(lo) + ".." + fmt(hi);
  if (a == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected " + want + ")");
  if (a->size() > max_rows) fail_at(&n, key, "has " + std::to_string(a->size()) + " rows (expected " + want + ")");
  std::vector<std::vector<double>> rows;
  for (std::size_t r = 0; r < a->size(); ++r) {
    const toml::node& rn = *a->get(r);
    const auto* ra = rn.as_array();
    if (ra == nullptr || ra->size() != inner)
      fail_at(&rn, key,
              "row " + std::to_string(r) + " is not " + std::to_string(inner) + " numbers (expected " + want + ")");
    std::vector<double> row;
    for (std::size_t i = 0; i < inner; ++i) {
      const toml::node& e = *ra->get(i);
      double x = 0;
      if (const auto* f = e.as_floating_point()) {
        x = f->get();
      } else if (const auto* k = e.as_integer()) {
        x = static_cast<double>(k->get());
      } else {
        fail_at(&e, key,
                "row " + std::to_string(r) + " element " + std::to_string(i) + " is " + type_name(e) + " (expected " +
                    want + ")");
      }
      if (!std::isfinite(x) || x < lo || x > hi) {
        fail_at(&e, key,
                "row " + std::to_string(r) + " element " + std::to_string(i) + " = " + fmt(x) +
                    " is out of range (expected " + want + ")");
      }
      row.push_back(x);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Pose Section::pose(std::string_view key) {
  Section s = table(key);
  Pose p = s.pose_fields();
  s.finish();
  return p;
}

Pose Section::pose_fields() {
  Pose p;
  const auto pos = reals<3>("position_mm", -1e5, 1e5);
  p.t = Vec3(pos[0], pos[1], pos[2]);
  const bool has_q = has("quaternion");
  const bool has_rpy = has("rpy_deg");
  if (has_q == has_rpy) {
    fail(has_q ? "rpy_deg" : "quaternion",
         "give exactly one orientation (expected quaternion = [w, x, y, z] or rpy_deg = [roll, pitch, yaw])");
  }
  if (has_q) {
    const auto q = reals<4>("quaternion", -1.0, 1.0);
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > 1e-3)
      fail("quaternion", "norm " + fmt(norm) + " is not 1 (expected a unit quaternion within 1e-3)");
    p.R = Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  } else {
    const auto r = reals<3>("rpy_deg", -360.0, 360.0);
    p.R = (Eigen::AngleAxisd(deg2rad(r[2]), Vec3::UnitZ()) * Eigen::AngleAxisd(deg2rad(r[1]), Vec3::UnitY()) *
           Eigen::AngleAxisd(deg2rad(r[0]), Vec3::UnitX()))
              .toRotationMatrix();
  }
  return p;
}

Section Section::table(std::string_view key) {
  const toml::node& n = node(key);
  const auto* t = n.as_table();
  if (t == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected a table)");
  return Section(*t, full(key), *file_);
}

std::vector<Section> Section::tables(std::string_view key, std::size_t min_n, std::size_t max_n) {
  const toml::node& n = node(key);
  const auto* a = n.as_array();
  const std::string want = std::to_string(min_n) + ".." + std::to_string(max_n) + " tables [[" + full(key) + "]]";
  if (a == nullptr) fail_at(&n, key, "is " + type_name(n) + " (expected " + want + ")");
  if (a->size() < min_n || a->size() > max_n)
    fail_at(&n, key, "has " + std::to_string(a->size()) + " entries (expected " + want + ")");
  std::vector<Section> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const auto* t = e.as_table();
    if (t == nullptr)
      fail_at(&e, key, "entry " + std::to_string(i) + " is " + type_name(e) + " (expected " + want + ")");
    out.emplace_back(*t, full(key) + "[" + std::to_string(i) + "]", *file_);
  }
  return out;
}

void Section::refuse_unknown(std::initializer_list<std::string_view> allowed) const {
  for (auto&& [k, v] : *table_) {
    bool ok = false;
    for (auto a : allowed) ok = ok || a == k.str();
    if (!ok) {
      std::uint32_t line = k.source().begin.line;
      if (line == 0) line = v.source().begin.line;
      throw ConfigError(*file_ + ":" + std::to_string(line == 0 ? 1 : line) + ": " + full(k.str()) +
                        ": unknown key (expected only the keys documented in config/cell.example.toml)");
    }
  }
}

void Section::finish() const {
  for (auto&& [k, v] : *table_) {
    if (seen_.find(k.str()) == seen_.end()) {
      std::uint32_t line = k.source().begin.line;
      if (line == 0) line = v.source().begin.line;
      throw ConfigError(*file_ + ":" + std::to_string(line == 0 ? 1 : line) + ": " + full(k.str()) +
                        ": unknown key (expected only the keys documented in config/cell.example.toml)");
    }
  }
}

}  // namespace ovicut::config
