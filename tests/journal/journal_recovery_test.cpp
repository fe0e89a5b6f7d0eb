// Crash recovery from the journal: which carcass was in the cell, in which phase.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <thread>

#include <fstream>
#include <sstream>
#include <vector>

#include "app/journal/journal.hpp"
#include "app/journal/journal_reader.hpp"
#include "temp_dir.hpp"

using namespace ovicut::app;
using ovicut::test::TempDir;

namespace {
enum Phase : std::uint8_t { kNone, kCarcassId, kClamp, kScan, kPlan, kCut, kPark, kSterilise, kUnclamp };
enum State : std::uint8_t { kStopped = 0, kIdle = 2, kExecute = 4, kHeld = 8, kAborted = 15, kSuspended = 11 };

JournalRecord r(RecordType t, std::uint32_t id, std::uint8_t phase, std::uint8_t state) {
  JournalRecord x;
  x.type = t;
  x.carcass_id = id;
  x.phase = phase;
  x.state = state;
  x.wall_ns = 1'797'156'000'000'000'000LL;
  return x;
}

void cycle(std::vector<JournalRecord>& v, std::uint32_t id, bool end) {
  v.push_back(r(RecordType::CarcassStart, id, kCarcassId, kExecute));
  for (std::uint8_t p : {kClamp, kScan, kPlan, kCut}) v.push_back(r(RecordType::Phase, id, p, kExecute));
  v.push_back(r(RecordType::CutDone, id, kCut, kExecute));
  if (!end) return;
  for (std::uint8_t p : {kPark, kSterilise, kUnclamp}) v.push_back(r(RecordType::Phase, id, p, kExecute));
  v.push_back(r(RecordType::CarcassEnd, id, kUnclamp, kSuspended));
}

std::string write(const TempDir& d, const std::vector<JournalRecord>& v) {
  const std::string p = d.file("cell.journal");
  Journal j(p);
  std::string err;
  EXPECT_TRUE(j.open(&err)) << err;
  for (const auto& x : v) EXPECT_TRUE(j.append(x));
  j.close();
  return p;
}
}  // namespace

TEST(JournalRecovery, NoJournalIsAFreshCell) {
  TempDir d;
  auto rec = read_journal(d.file("none.journal"));
  ASSERT_TRUE(rec.has_value()) << rec.error().what;
  EXPECT_EQ(rec->records, 0U);
  EXPECT_FALSE(rec->carcass_in_cell);
  EXPECT_EQ(rec->last_carcass_id, 0U);
}

TEST(JournalRecovery, CompleteCyclesLeaveNoCarcassInTheCell) {
  TempDir d;
  std::vector<JournalRecord> v{r(RecordType::Startup, 0, kNone, kStopped)};
  for (std::uint32_t id = 1; id <= 3; ++id) cycle(v, id, true);
  auto rec = read_journal(write(d, v));
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->records, v.size());
  EXPECT_FALSE(rec->carcass_in_cell);
  EXPECT_EQ(rec->carcass_id, 0U);
  EXPECT_TRUE(rec->last_cycle_ended);
  EXPECT_EQ(rec->last_carcass_id, 3U);
  EXPECT_EQ(rec->last_state, kSuspended);
  EXPECT_EQ(rec->last_phase, kUnclamp);
}

TEST(JournalRecovery, UnfinishedCycleNamesTheCarcassAndItsPhase) {
  TempDir d;
  std::vector<JournalRecord> v{r(RecordType::Startup, 0, kNone, kStopped)};
  cycle(v, 16, true);
  cycle(v, 17, false);  // killed while cutting carcass 17
  v.push_back(r(RecordType::Alarm, 17, kCut, kHeld));
  auto rec = read_journal(write(d, v));
  ASSERT_TRUE(rec.has_value());
  EXPECT_TRUE(rec->carcass_in_cell);
  EXPECT_EQ(rec->carcass_id, 17U);
  EXPECT_EQ(rec->last_phase, kCut);
  EXPECT_EQ(rec->last_state, kHeld);
  EXPECT_FALSE(rec->last_cycle_ended);
  EXPECT_EQ(rec->last_carcass_id, 17U);
}

TEST(JournalRecovery, RestartKeepsTheCarcassUntilItsEnd) {
  TempDir d;
  std::vector<JournalRecord> v;
  cycle(v, 5, false);
  v.push_back(r(RecordType::Startup, 0, kNone, kStopped));      // restart after the crash
  v.push_back(r(RecordType::StateChange, 0, kNone, kAborted));  // the controller's own records,
  v.push_back(r(RecordType::CarcassEnd, 4, kNone, kAborted));   // an end of another carcass
  auto rec = read_journal(write(d, v));
  ASSERT_TRUE(rec.has_value());
  EXPECT_TRUE(rec->carcass_in_cell) << "a restart or a stray end does not take the carcass out";
  EXPECT_EQ(rec->carcass_id, 5U);
  EXPECT_EQ(rec->last_phase, kCut) << "records of no carcass do not move the carcass's phase";
  EXPECT_EQ(rec->last_state, kAborted);

  v.push_back(r(RecordType::CarcassEnd, 5, kNone, kIdle));  // Clear: carcass 5 leaves, aborted
  rec = read_journal(write(d, v));
  ASSERT_TRUE(rec.has_value());
  EXPECT_FALSE(rec->carcass_in_cell);
  EXPECT_TRUE(rec->last_cycle_ended);
  EXPECT_EQ(rec->last_carcass_id, 5U);
}

TEST(JournalRecovery, TornLastRecordFallsBackToThePreviousPhase) {
  TempDir d;
  std::vector<JournalRecord> v;
  cycle(v, 8, false);
  v.pop_back();                                                // ... Phase(cut) is the last whole record
  v.push_back(r(RecordType::CarcassEnd, 8, kUnclamp, kIdle));  // the end, torn by the crash
  const std::string p = write(d, v);
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  ASSERT_EQ(::truncate(p.c_str(), static_cast<off_t>(ss.str().size() - 30)), 0);
  auto rec = read_journal(p);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->skipped, 1U);
  EXPECT_TRUE(rec->carcass_in_cell) << "an end record cut short is not an end";
  EXPECT_EQ(rec->carcass_id, 8U);
  EXPECT_EQ(rec->last_phase, kCut);
}

TEST(JournalRecovery, UnreadableJournalIsAnError) {
  TempDir d;
  const std::string file = write(d, {r(RecordType::Startup, 0, 0, 0)});
  const std::string p = file + "/under-a-file";  // ENOTDIR: exists-or-not is unknown, so an error
  auto rec = read_journal(p);
  ASSERT_FALSE(rec.has_value());
  EXPECT_NE(rec.error().what.find(p + ": cannot open the journal"), std::string::npos) << rec.error().what;
}

// A real process killed (SIGKILL) while it journals: whatever reached the file
// reads back as an ordered prefix of what was appended, and the journal takes
// new records after it.
TEST(JournalRecovery, ProcessKilledWhileJournalingLeavesAReadablePrefix) {
  TempDir d;
  const std::string p = d.file("cell.journal");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Journal j(p, 1024);
    std::string err;
    if (!j.open(&err)) ::_exit(3);
    j.append(r(RecordType::CarcassStart, 42, kCarcassId, kExecute));
    for (std::int32_t i = 0; i < 50'000'000; ++i) {
      JournalRecord x = r(RecordType::Phase, 42, kScan, kExecute);
      x.a = i;
      while (!j.append(x)) std::this_thread::yield();
      if (i % 16 == 0) j.request_sync();
    }
    ::_exit(0);
  }
  struct stat st {};
  for (int i = 0; i < 10000; ++i) {  // at most ~10 s
    if (::stat(p.c_str(), &st) == 0 && st.st_size > 200 * 1024) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child was still journaling when killed";
  ASSERT_GT(st.st_size, 200 * 1024);

  std::int32_t next = 0;
  bool ordered = true;
  auto scan = for_each_journal_record(p, [&](const JournalRecord& x, std::size_t) {
    if (x.type != RecordType::Phase) return;
    ordered = ordered && x.a == next;
    ++next;
  });
  ASSERT_TRUE(scan.has_value());
  EXPECT_TRUE(ordered);
  EXPECT_GT(next, 1000);
  EXPECT_LE(scan->skipped, 1U);
  auto rec = read_journal(p);
  ASSERT_TRUE(rec.has_value());
  EXPECT_TRUE(rec->carcass_in_cell);
  EXPECT_EQ(rec->carcass_id, 42U);
  EXPECT_EQ(rec->last_phase, kScan);

  {  // restart: the controller journals on after the kill
    Journal j(p);
    std::string err;
    ASSERT_TRUE(j.open(&err)) << err;
    ASSERT_TRUE(j.append(r(RecordType::Startup, 0, kNone, kStopped)));
    ASSERT_TRUE(j.append(r(RecordType::CarcassEnd, 42, kNone, kAborted)));
    j.close();
  }
  rec = read_journal(p);
  ASSERT_TRUE(rec.has_value());
  EXPECT_FALSE(rec->carcass_in_cell);
  EXPECT_EQ(rec->skipped, scan->skipped);
}
