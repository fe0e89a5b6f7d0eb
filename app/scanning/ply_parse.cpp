#include "app/scanning/ply_parse.hpp"

#include "app/scanning/scan_text.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace ovicut::app {

using namespace scan_text;

namespace {

enum class Type { None, I8, U8, I16, U16, I32, U32, F32, F64 };

Type type_of(std::string_view s) {
  if (s == "char" || s == "int8") return Type::I8;
  if (s == "uchar" || s == "uint8") return Type::U8;
  if (s == "short" || s == "int16") return Type::I16;
  if (s == "ushort" || s == "uint16") return Type::U16;
  if (s == "int" || s == "int32") return Type::I32;
  if (s == "uint" || s == "uint32") return Type::U32;
  if (s == "float" || s == "float32") return Type::F32;
  if (s == "double" || s == "float64") return Type::F64;
  return Type::None;
}
std::size_t size_of(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    case Type::F64:
      return 8;
    case Type::None:
      return 0;
  }
  return 0;
}
double load(const char* p, Type t) {
  switch (t) {
    case Type::I8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case Type::U8: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case Type::I16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case Type::U16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case Type::I32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case Type::U32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case Type::F32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case Type::F64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case Type::None:
      return 0;
  }
  return 0;
}

struct Property {
  Type type = Type::None;        // scalar type, or the list's item type
  Type count_type = Type::None;  // list: the count's type; None for scalars
  std::string name;
};
struct Element {
  std::string name;
  std::size_t count = 0;
  std::size_t line = 0;
  std::vector<Property> props;
};

}  // namespace

bool parse_ply(std::span<const char> bytes, const std::string& name, std::size_t max_points, cloud::PointCloud& out,
               std::string& err) {
  Lines L{bytes};
  std::string_view ln;
  if (!L.next(ln) || ln != "ply") return err = at_line(name, 1, "bad header: first line is not \"ply\""), false;
  enum class Fmt { None, Ascii, Binary } fmt = Fmt::None;
  std::vector<Element> elems;
  std::array<std::string_view, 6> t{};
  bool ended = false;
  while (L.next(ln)) {
    const std::size_t n = split(ln, t);
    if (n == 0) continue;
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      ended = true;
      break;
    }
    if (t[0] == "format") {
      if (n != 3) return err = at_line(name, L.line, "bad header: format needs a type and a version"), false;
      if (t[1] == "ascii")
        fmt = Fmt::Ascii;
      else if (t[1] == "binary_little_endian")
        fmt = Fmt::Binary;
      else
        return err = at_line(name, L.line,
                             "unsupported format \"" + std::string(t[1]) + "\" (ascii or binary_little_endian)"),
               false;
      continue;
    }
    if (t[0] == "element") {
      double c = 0;
      if (n != 3 || !to_double(t[2], c) || c < 0 || c != std::floor(c))
        return err = at_line(name, L.line, "bad header: element needs a name and a count"), false;
      // Every row takes at least a byte (a line in ascii): a larger count
      // cannot be in the file, and it must not reach a size_t (fuzz finding).
      if (c > static_cast<double>(bytes.size()))
        return err = at_line(name, L.line,
                             "count larger than the data: element " + std::string(t[1]) + " declares " +
                                 std::string(t[2]) + " rows in a file of " + std::to_string(bytes.size()) + " bytes"),
               false;
      elems.push_back(Element{std::string(t[1]), static_cast<std::size_t>(c), L.line, {}});
      continue;
    }
    if (t[0] == "property") {
      if (elems.empty()) return err = at_line(name, L.line, "bad header: property before any element"), false;
      Property p;
      if (n >= 2 && t[1] == "list") {
        if (n != 5) return err = at_line(name, L.line, "bad header: property list needs two types and a name"), false;
        p.count_type = type_of(t[2]);
        p.type = type_of(t[3]);
        if (p.count_type == Type::None || p.type == Type::None || p.count_type == Type::F32 ||
            p.count_type == Type::F64)
          return err = at_line(name, L.line, "bad header: bad list type"), false;
        p.name = std::string(t[4]);
      } else {
        if (n != 3) return err = at_line(name, L.line, "bad header: property needs a type and a name"), false;
        p.type = type_of(t[1]);
        if (p.type == Type::None)
          return err = at_line(name, L.line, "bad header: unknown property type \"" + std::string(t[1]) + "\""), false;
        p.name = std::string(t[2]);
      }
      elems.back().props.push_back(p);
      continue;
    }
    return err = at_line(name, L.line, "bad header: unknown keyword \"" + std::string(t[0]) + "\""), false;
  }
  if (!ended) return err = at_line(name, L.line, "bad header: no end_header"), false;
  if (fmt == Fmt::None) return err = at_line(name, L.line, "bad header: no format line"), false;
  std::size_t vi = elems.size();
  for (std::size_t i = 0; i < elems.size(); ++i)
    if (elems[i].name == "vertex") {
      vi = i;
      break;
    }
  if (vi == elems.size()) return err = at_line(name, L.line, "bad header: no vertex element"), false;
  const Element& V = elems[vi];
  std::array<int, 3> xyz{-1, -1, -1};
  for (std::size_t k = 0; k < V.props.size(); ++k) {
    const std::string& pn = V.props[k].name;
    const int axis = pn == "x" ? 0 : pn == "y" ? 1 : pn == "z" ? 2 : -1;
    if (axis < 0) continue;
    if (V.props[k].count_type != Type::None || (V.props[k].type != Type::F32 && V.props[k].type != Type::F64))
      return err = at_line(name, V.line, "bad header: vertex property " + pn + " must be float or double"), false;
    xyz[static_cast<std::size_t>(axis)] = static_cast<int>(k);
  }
  for (int a = 0; a < 3; ++a)
    if (xyz[static_cast<std::size_t>(a)] < 0)
      return err = at_line(name, V.line, std::string("bad header: vertex has no ") + "xyz"[a] + " property"), false;
  if (V.count > max_points || V.count > out.capacity())
    return err = at_line(name, V.line,
                         std::to_string(V.count) + " vertices exceed the capacity of " +
                             std::to_string(std::min(max_points, out.capacity())) + " points per scan"),
           false;
  out.clear();

  if (fmt == Fmt::Ascii) {
    std::array<std::string_view, 64> tok{};
    for (std::size_t e = 0; e <= vi; ++e) {
      const Element& E = elems[e];
      for (std::size_t r = 0; r < E.count; ++r) {
        if (!L.next(ln))
          return err = at_line(name, L.line + 1,
                               "count larger than the data: element " + E.name + " declares " +
                                   std::to_string(E.count) + ", the file ends after " + std::to_string(r)),
                 false;
        if (e != vi) continue;
        const std::size_t n = split(ln, tok);
        if (n < V.props.size())
          return err = at_line(name, L.line,
                               "vertex " + std::to_string(r) + " has " + std::to_string(n) +
                                   " values, the header declares " + std::to_string(V.props.size())),
                 false;
        std::array<double, 3> v{};
        for (std::size_t a = 0; a < 3; ++a) {
          const std::string_view s = tok[static_cast<std::size_t>(xyz[a])];
          if (!to_double(s, v[a])) return err = at_line(name, L.line, "bad number \"" + std::string(s) + "\""), false;
        }
        if (!finite3(v[0], v[1], v[2])) return err = at_line(name, L.line, "NaN or infinite coordinate"), false;
        out.push_back(cloud::Point(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])));
      }
    }
    return true;
  }

  // binary_little_endian
  std::size_t pos = L.pos;
  const std::size_t size = bytes.size();
  const char* b = bytes.data();
  auto skip_element = [&](const Element& E) -> bool {
    for (std::size_t r = 0; r < E.count; ++r)
      for (const Property& p : E.props) {
        if (p.count_type == Type::None) {
          pos += size_of(p.type);
          continue;
        }
        if (pos + size_of(p.count_type) > size) return false;
        const double c = load(b + pos, p.count_type);
        pos += size_of(p.count_type);
        if (c < 0) return false;
        pos += static_cast<std::size_t>(c) * size_of(p.type);
      }
    return pos <= size;
  };
  for (std::size_t e = 0; e < vi; ++e)
    if (!skip_element(elems[e]))
      return err = at_byte(name, size, "count larger than the data in element " + elems[e].name), false;
  bool fixed = true;
  std::size_t stride = 0;
  std::array<std::size_t, 3> off{};
  for (std::size_t k = 0; k < V.props.size(); ++k) {
    if (V.props[k].count_type != Type::None) fixed = false;
    for (std::size_t a = 0; a < 3; ++a)
      if (static_cast<int>(k) == xyz[a]) off[a] = stride;
    stride += size_of(V.props[k].type);
  }
  const Type tx = V.props[static_cast<std::size_t>(xyz[0])].type, ty = V.props[static_cast<std::size_t>(xyz[1])].type,
             tz = V.props[static_cast<std::size_t>(xyz[2])].type;
  if (fixed) {
    const std::size_t need = V.count * stride;
    if (pos + need > size)
      return err = at_byte(name, size,
                           "count larger than the data: " + std::to_string(V.count) + " vertices of " +
                               std::to_string(stride) + " bytes need " + std::to_string(need) + " bytes from byte " +
                               std::to_string(pos)),
             false;
    out.resize(V.count);
    cloud::Point* dst = out.data();
    const bool packed_float =
        tx == Type::F32 && ty == Type::F32 && tz == Type::F32 && off[1] == off[0] + 4 && off[2] == off[0] + 8;
    for (std::size_t r = 0; r < V.count; ++r) {
      const char* rec = b + pos + r * stride;
      float x, y, z;
      if (packed_float) {
        float v[3];
        std::memcpy(v, rec + off[0], 12);
        x = v[0], y = v[1], z = v[2];
      } else {
        const double dx = load(rec + off[0], tx), dy = load(rec + off[1], ty), dz = load(rec + off[2], tz);
        if (!finite3(dx, dy, dz)) {
          out.clear();
          return err = at_byte(name, pos + r * stride, "NaN or infinite coordinate in vertex " + std::to_string(r)),
                 false;
        }
        x = static_cast<float>(dx), y = static_cast<float>(dy), z = static_cast<float>(dz);
      }
      if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
        out.clear();
        return err = at_byte(name, pos + r * stride, "NaN or infinite coordinate in vertex " + std::to_string(r)),
               false;
      }
      dst[r] = cloud::Point(x, y, z);
    }
    return true;
  }
  // vertex records with list properties: walk property by property
  for (std::size_t r = 0; r < V.count; ++r) {
    const std::size_t rec = pos;
    std::array<double, 3> v{};
    for (std::size_t k = 0; k < V.props.size(); ++k) {
      const Property& p = V.props[k];
      if (p.count_type != Type::None) {
        if (pos + size_of(p.count_type) > size) break;
        const double c = load(b + pos, p.count_type);
        pos += size_of(p.count_type) + (c > 0 ? static_cast<std::size_t>(c) : 0) * size_of(p.type);
        continue;
      }
      if (pos + size_of(p.type) > size) {
        pos = size + 1;
        break;
      }
      for (std::size_t a = 0; a < 3; ++a)
        if (static_cast<int>(k) == xyz[a]) v[a] = load(b + pos, p.type);
      pos += size_of(p.type);
    }
    if (pos > size)
      return err = at_byte(name, size,
                           "count larger than the data: the file ends in vertex " + std::to_string(r) + " of " +
                               std::to_string(V.count)),
             false;
    if (!finite3(v[0], v[1], v[2]))
      return err = at_byte(name, rec, "NaN or infinite coordinate in vertex " + std::to_string(r)), false;
    out.push_back(cloud::Point(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])));
  }
  return true;
}

}  // namespace ovicut::app
