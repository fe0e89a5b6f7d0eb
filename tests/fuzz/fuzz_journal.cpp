// libFuzzer target: the journal reader (app/journal/journal_reader.hpp,
// journal_format.hpp). Two passes per input:
// - the input as a journal file (through a memfd, so the real file reader
//   runs): every line is a record or skipped, the recovery rule never crashes;
// - each line of the input with its CRC appended, so that the field parser
//   behind the CRC is reached: a line that parses formats back to a line that
//   parses to the same record.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "app/journal/journal_format.hpp"
#include "app/journal/journal_reader.hpp"

namespace {
using ovicut::app::JournalRecord;

bool same(const JournalRecord& x, const JournalRecord& y) {
  return x.type == y.type && x.state == y.state && x.phase == y.phase && x.code == y.code &&
         x.carcass_id == y.carcass_id && x.wall_ns == y.wall_ns && x.mono_ns == y.mono_ns && x.a == y.a && x.b == y.b &&
         std::strcmp(x.text, y.text) == 0;
}

void round_trip(const JournalRecord& r) {
  char buf[ovicut::app::kJournalLineMax];
  const std::size_t n = ovicut::app::format_journal_line(r, {}, buf, sizeof buf);
  if (n == 0 || buf[n - 1] != '\n') std::abort();
  JournalRecord back;
  if (!ovicut::app::parse_journal_line(std::string_view(buf, n - 1), back)) std::abort();
  if (!same(r, back)) std::abort();
}

void as_file(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("journal", 0);
  if (fd < 0) std::abort();
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
  char path[64];
  std::snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
  ovicut::app::JournalRecoveryBuilder b;
  const auto scan =
      ovicut::app::for_each_journal_record(path, [&](const JournalRecord& r, std::size_t) { b.add(r), round_trip(r); });
  if (!scan) std::abort();
}

void with_crc(std::string_view text) {
  std::string line;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    line.assign(text.substr(0, nl));
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    char crc[16];
    std::snprintf(crc, sizeof crc, " crc=%08x", ovicut::app::crc32(line.data(), line.size()));
    line += crc;
    JournalRecord r;
    if (ovicut::app::parse_journal_line(line, r)) round_trip(r);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  as_file(data, size);
  with_crc(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
