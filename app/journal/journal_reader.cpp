#include "app/journal/journal_reader.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "app/journal/journal_format.hpp"

namespace ovicut::app {
namespace {
constexpr std::size_t kLongestLine = 4096;

JournalError make_error(const std::string& path, const char* what, int err) {
  JournalError e;
  e.errno_value = err;
  e.what = path + ": " + what + (err ? std::string(": ") + std::strerror(err) : std::string());
  return e;
}
}  // namespace

Expected<JournalScan, JournalError> for_each_journal_record(
    const std::string& path, const std::function<void(const JournalRecord&, std::size_t)>& visit) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) return unexpected(make_error(path, "cannot open the journal", errno));
  JournalScan scan;
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    const bool complete = !in.eof();  // getline hit EOF before a '\n'
    if (line.empty() && complete) continue;
    JournalRecord r;
    if (complete && line.size() < kLongestLine && parse_journal_line(line, r)) {
      ++scan.records;
      visit(r, no);
    } else {
      ++scan.skipped;
      if (scan.first_skipped_line == 0) scan.first_skipped_line = no;
    }
  }
  if (in.bad()) return unexpected(make_error(path, "cannot read the journal", errno));
  return scan;
}

void JournalRecoveryBuilder::add(const JournalRecord& r) {
  ++rec_.records;
  rec_.last_state = r.state;
  switch (r.type) {
    case RecordType::CarcassStart:
      rec_.carcass_in_cell = true;
      rec_.carcass_id = r.carcass_id;
      rec_.last_carcass_id = r.carcass_id;
      rec_.last_cycle_ended = false;
      rec_.last_phase = r.phase;
      return;
    case RecordType::CarcassEnd:
      if (rec_.carcass_in_cell && r.carcass_id == rec_.carcass_id) {
        rec_.carcass_in_cell = false;
        rec_.carcass_id = 0;
        rec_.last_cycle_ended = true;
        rec_.last_phase = r.phase;
      }
      return;
    case RecordType::Startup:
      return;
    default:
      if (!rec_.carcass_in_cell || r.carcass_id == rec_.carcass_id) rec_.last_phase = r.phase;
      return;
  }
}

Expected<JournalRecovery, JournalError> read_journal(const std::string& path) {
  JournalRecoveryBuilder b;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 && errno == ENOENT) return b.result();
  auto scan = for_each_journal_record(path, [&](const JournalRecord& r, std::size_t) { b.add(r); });
  if (!scan) return unexpected(scan.error());
  b.result().skipped = scan->skipped;
  return b.result();
}

}  // namespace ovicut::app
