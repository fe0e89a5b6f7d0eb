#include "app/journal/journal_format.hpp"

#include <array>
#include <charconv>
#include <cstring>

#include "app/support/bounded_writer.hpp"

namespace ovicut::app {
namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

// The journal's fields on top of the bounded writer: a numbered name.
class Out : public BoundedWriter {
 public:
  using BoundedWriter::BoundedWriter;
  void name(const char* const* table, std::size_t count, std::uint8_t i) {
    num(static_cast<unsigned>(i));
    if (table == nullptr || i >= count || table[i] == nullptr) return;
    const char* s = table[i];
    std::size_t k = 0;
    for (; k < kJournalNameMax && s[k] != '\0'; ++k) {
      const char c = s[k];
      const bool ok =
          (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
      if (!ok) break;
    }
    if (k == 0) return;
    put(':');
    put(std::string_view(s, k));
  }
};

void civil_from_days(std::int64_t z, std::int64_t& y, unsigned& m, unsigned& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2 ? 1 : 0);
}

std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void digits(char* p, std::uint64_t v, int n) {
  for (int i = n - 1; i >= 0; --i) {
    p[i] = static_cast<char>('0' + v % 10);
    v /= 10;
  }
}

bool read_digits(std::string_view s, std::size_t at, int n, std::uint64_t& v) {
  v = 0;
  for (int i = 0; i < n; ++i) {
    const char c = s[at + static_cast<std::size_t>(i)];
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

// Consumes "key=" then an integer up to the next space (or ':' for names).
template <typename I>
bool take_num(std::string_view& s, std::string_view key, I& v, bool allow_name = false) {
  if (s.substr(0, key.size()) != key) return false;
  s.remove_prefix(key.size());
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr == s.data()) return false;
  s.remove_prefix(static_cast<std::size_t>(r.ptr - s.data()));
  if (allow_name && !s.empty() && s.front() == ':') {
    const std::size_t sp = s.find(' ');
    if (sp == std::string_view::npos) return false;
    s.remove_prefix(sp);
  }
  if (s.empty() || s.front() != ' ') return false;
  s.remove_prefix(1);
  return true;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) {
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = kCrcTable[(crc ^ p[i]) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

std::size_t format_utc_ns(std::int64_t ns, char* buf, std::size_t cap) {
  constexpr std::size_t kLen = 30;
  if (cap < kLen) return 0;
  if (ns < 0) ns = 0;
  const std::int64_t secs = ns / 1'000'000'000;
  const auto frac = static_cast<std::uint64_t>(ns % 1'000'000'000);
  std::int64_t y = 0;
  unsigned mo = 0;
  unsigned d = 0;
  civil_from_days(secs / 86400, y, mo, d);
  const auto sod = static_cast<std::uint64_t>(secs % 86400);
  std::memcpy(buf, "0000-00-00T00:00:00.000000000Z", kLen);
  digits(buf, static_cast<std::uint64_t>(y % 10000), 4);
  digits(buf + 5, mo, 2);
  digits(buf + 8, d, 2);
  digits(buf + 11, sod / 3600, 2);
  digits(buf + 14, (sod / 60) % 60, 2);
  digits(buf + 17, sod % 60, 2);
  digits(buf + 20, frac, 9);
  return kLen;
}

bool parse_utc_ns(std::string_view s, std::int64_t& ns) {
  if (s.size() != 30 || s[4] != '-' || s[7] != '-' || s[10] != 'T' || s[13] != ':' || s[16] != ':' || s[19] != '.' ||
      s[29] != 'Z')
    return false;
  std::uint64_t y = 0, mo = 0, d = 0, h = 0, mi = 0, se = 0, fr = 0;
  if (!read_digits(s, 0, 4, y) || !read_digits(s, 5, 2, mo) || !read_digits(s, 8, 2, d) || !read_digits(s, 11, 2, h) ||
      !read_digits(s, 14, 2, mi) || !read_digits(s, 17, 2, se) || !read_digits(s, 20, 9, fr))
    return false;
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || se > 60) return false;
  // int64 ns since 1970 reach 2262-04-11, and format_utc_ns prints nothing
  // before 1970: other years would overflow or not read back (fuzz finding).
  if (y < 1970 || y > 2261) return false;
  const std::int64_t days =
      days_from_civil(static_cast<std::int64_t>(y), static_cast<unsigned>(mo), static_cast<unsigned>(d));
  ns = ((days * 86400 + static_cast<std::int64_t>(h * 3600 + mi * 60 + se)) * 1'000'000'000) +
       static_cast<std::int64_t>(fr);
  return true;
}

std::size_t format_journal_line(const JournalRecord& r, const JournalNames& names, char* buf, std::size_t cap) {
  if (cap < kJournalLineMax) return 0;
  const std::size_t t = format_utc_ns(r.wall_ns, buf, cap);
  Out o(buf + t, cap - t);
  o.put(" mono=");
  o.num(r.mono_ns);
  o.put(" carcass=");
  o.num(r.carcass_id);
  o.put(" type=");
  o.put(record_type_name(r.type));
  o.put(" state=");
  o.name(names.states, names.state_count, r.state);
  o.put(" phase=");
  o.name(names.phases, names.phase_count, r.phase);
  o.put(" code=");
  o.num(r.code);
  o.put(" a=");
  o.num(r.a);
  o.put(" b=");
  o.num(r.b);
  o.put(" text=\"");
  for (std::size_t i = 0; i < kJournalTextSize && r.text[i] != '\0'; ++i) {
    const auto c = static_cast<unsigned char>(r.text[i]);
    if (c == '"' || c == '\\') {
      o.put('\\');
      o.put(static_cast<char>(c));
    } else if (c >= 0x20 && c < 0x7f) {
      o.put(static_cast<char>(c));
    } else {
      o.put("\\x");
      o.hex_digit(static_cast<unsigned>(c) >> 4U);
      o.hex_digit(static_cast<unsigned>(c));
    }
  }
  o.put('"');
  const std::size_t body = t + o.size();
  o.put(" crc=");
  o.hex8(crc32(buf, body));
  o.put('\n');
  return o.ok() ? t + o.size() : 0;
}

bool parse_journal_line(std::string_view line, JournalRecord& out) {
  constexpr std::string_view kCrc = " crc=";
  if (line.size() < 30 + kCrc.size() + 8) return false;
  const std::size_t body = line.size() - kCrc.size() - 8;
  if (line.substr(body, kCrc.size()) != kCrc) return false;
  std::uint32_t want = 0;
  for (std::size_t i = body + kCrc.size(); i < line.size(); ++i) {
    const int h = hex_value(line[i]);
    if (h < 0) return false;
    want = (want << 4) | static_cast<std::uint32_t>(h);
  }
  if (crc32(line.data(), body) != want) return false;

  out = JournalRecord{};
  std::string_view s = line.substr(0, body);
  if (!parse_utc_ns(s.substr(0, 30), out.wall_ns)) return false;
  s.remove_prefix(30);
  if (s.empty() || s.front() != ' ') return false;
  s.remove_prefix(1);
  unsigned state = 0;
  unsigned phase = 0;
  if (!take_num(s, "mono=", out.mono_ns) || !take_num(s, "carcass=", out.carcass_id)) return false;
  if (s.substr(0, 5) != "type=") return false;
  s.remove_prefix(5);
  const std::size_t sp = s.find(' ');
  if (sp == std::string_view::npos || !parse_record_type(s.substr(0, sp), out.type)) return false;
  s.remove_prefix(sp + 1);
  if (!take_num(s, "state=", state, true) || !take_num(s, "phase=", phase, true) || !take_num(s, "code=", out.code) ||
      !take_num(s, "a=", out.a) || !take_num(s, "b=", out.b))
    return false;
  if (state > 255 || phase > 255) return false;
  out.state = static_cast<std::uint8_t>(state);
  out.phase = static_cast<std::uint8_t>(phase);
  if (s.substr(0, 6) != "text=\"" || s.size() < 7 || s.back() != '"') return false;
  s = s.substr(6, s.size() - 7);
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '"') return false;
    if (c == '\\') {
      if (i + 1 >= s.size()) return false;
      const char e = s[++i];
      if (e == '"' || e == '\\') {
        c = e;
      } else if (e == 'x' && i + 2 < s.size()) {
        const int hi = hex_value(s[i + 1]);
        const int lo = hex_value(s[i + 2]);
        if (hi < 0 || lo < 0) return false;
        c = static_cast<char>((hi << 4) | lo);
        i += 2;
      } else {
        return false;
      }
    }
    if (n + 1 >= kJournalTextSize) return false;
    out.text[n++] = c;
  }
  return true;
}

}  // namespace ovicut::app
