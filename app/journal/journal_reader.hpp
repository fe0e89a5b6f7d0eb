#pragma once
// Reading the journal back: at start-up (crash recovery) and in tests /
// `ovicut sim` (is the journal complete?). Start-up code: allocates, blocks.
//
// A line is a record only if it ends with '\n', its CRC matches and it parses
// (journal_format.hpp); every other non-empty line is skipped and counted.
// Empty lines are ignored.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "algo/base/expected.hpp"
#include "app/journal/journal_record.hpp"

namespace ovicut::app {

// Start-up only (not on the control path), so a std::string is fine here.
struct JournalError {
  int errno_value = 0;
  std::string what;  // "PATH: what went wrong"
};

struct JournalScan {
  std::size_t records = 0;
  std::size_t skipped = 0;
  std::size_t first_skipped_line = 0;  // 1-based; 0: none skipped
};

// Calls visit(record, line number) for each valid record, in file order.
// Error: the file cannot be opened or read (a missing file is an error here).
Expected<JournalScan, JournalError> for_each_journal_record(
    const std::string& path, const std::function<void(const JournalRecord&, std::size_t)>& visit);

// What the journal says about the cell when the controller starts.
//
// Recovery rule (docs/services.md): the cell holds one carcass at a time. A
// CarcassStart opens carcass N; the CarcassEnd of carcass N closes it; a
// CarcassEnd of another id does not (conservative: I8). A CarcassStart while
// one is open replaces it (the older one's end was lost; the newer one is in
// the cell). Startup records change nothing: a carcass open before a restart
// is still in the cell after it.
struct JournalRecovery {
  std::size_t records = 0;
  std::size_t skipped = 0;
  bool carcass_in_cell = false;       // a CarcassStart without its CarcassEnd
  std::uint32_t carcass_id = 0;       // that carcass (0 if none)
  std::uint8_t last_phase = 0;        // phase of the open carcass's last record, else of the last record
  std::uint8_t last_state = 0;        // state of the last record
  bool last_cycle_ended = false;      // the last CarcassStart has its CarcassEnd
  std::uint32_t last_carcass_id = 0;  // id of the last CarcassStart (0: none): a counter resumes after it
};

// Folds records into a JournalRecovery by the rule above (usable on any
// record stream, e.g. a test's).
class JournalRecoveryBuilder {
 public:
  void add(const JournalRecord& r);
  [[nodiscard]] const JournalRecovery& result() const { return rec_; }
  JournalRecovery& result() { return rec_; }

 private:
  JournalRecovery rec_;
};

// Reads the whole journal. A journal that does not exist yet is a fresh cell:
// a recovery with no records, no carcass. Error: it exists but cannot be read.
Expected<JournalRecovery, JournalError> read_journal(const std::string& path);

}  // namespace ovicut::app
