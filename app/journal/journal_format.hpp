#pragma once
// The journal's line format (docs/services.md), one record per line:
//
//   2026-12-13T10:00:00.123456789Z mono=5000000 carcass=17 type=phase
//   state=4:Execute phase=2:scan code=0 a=0 b=0 text="scan" crc=1c291ca3
//
// (one line on disk). Fields are in this fixed order. `state` and `phase` are
// the numeric index, then ':' and the name when the controller gave the
// journal its name tables (the index is authoritative; the name is for
// people). `text` is quoted: printable ASCII as is, `"` and `\` escaped with
// a backslash, any other byte as \xNN. `crc` is the CRC-32 (IEEE 802.3, as
// zlib's crc32) of every byte of the line before " crc=", in 8 lower-case hex
// digits. A line without its newline, with a bad CRC or that does not parse
// is not a record.
//
// Formatting writes into a caller's buffer and never allocates; parsing is
// for start-up and tests.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/journal/journal_record.hpp"

namespace ovicut::app {

// Name tables for the state and phase indices (static storage: the journal
// keeps the pointers). Indices beyond a table, or no table, print the index
// only. Names longer than kJournalNameMax or with characters other than
// [A-Za-z0-9_-] are cut at the first such character.
struct JournalNames {
  const char* const* states = nullptr;
  std::size_t state_count = 0;
  const char* const* phases = nullptr;
  std::size_t phase_count = 0;
};
inline constexpr std::size_t kJournalNameMax = 24;

// Upper bound of one formatted line, newline included.
inline constexpr std::size_t kJournalLineMax = 768;

// CRC-32 (reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
// Chain calls by passing the previous result as crc.
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

// Formats r as one line ending in '\n' into buf (capacity cap >=
// kJournalLineMax). Returns the length, or 0 if cap is too small.
std::size_t format_journal_line(const JournalRecord& r, const JournalNames& names, char* buf, std::size_t cap);

// Parses one line (without its '\n'): false if the CRC is wrong or any field
// is malformed; out is then unspecified.
bool parse_journal_line(std::string_view line, JournalRecord& out);

// UTC time stamp "YYYY-MM-DDTHH:MM:SS.nnnnnnnnnZ" (30 characters) for ns since
// 1970 (negative values print as 1970). Returns the length written.
std::size_t format_utc_ns(std::int64_t ns, char* buf, std::size_t cap);
// Inverse of format_utc_ns (exactly that shape); false if malformed or the
// year is outside 1970..2261 (what int64 ns since 1970 can hold).
bool parse_utc_ns(std::string_view s, std::int64_t& ns);

}  // namespace ovicut::app
