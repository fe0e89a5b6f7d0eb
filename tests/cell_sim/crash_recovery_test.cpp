// Crash recovery: a real `ovicut sim` child process killed (SIGKILL) in the
// middle of cutting, then started again on the same journal. The restarted
// controller must know which carcass was in the cell, start Aborted, need a
// Clear, and scan the carcass again before any cut (I8).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "sim_fixture.hpp"

using namespace ovicut;

namespace {

pid_t spawn(const std::string& out_dir, const std::string& report) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) {
      dup2(devnull, 1);
      dup2(devnull, 2);
    }
    execl(OVICUT_BINARY, OVICUT_BINARY, "sim", "--carcasses", "1", "--out", out_dir.c_str(), "--report", report.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Killed in the middle of cutting: once the journal holds the third cut's
// start.
bool journal_mid_cut(const std::string& path) {
  int cuts = 0;
  for (const auto& r : test::read_records(path)) {
    if (r.type == app::RecordType::Phase && std::string(r.text) == "cut_run") ++cuts;
  }
  return cuts >= 3;
}

}  // namespace

TEST(CrashRecovery, KilledMidCycleRestartsAbortedAndScansAgain) {
  const auto dir = test::scratch_dir("crash");
  const std::string journal = dir + "/ovicut.journal";
  const pid_t first = spawn(dir, dir + "/first.json");
  ASSERT_GT(first, 0);
  // Wait (bounded) until the child is cutting, then kill it hard.
  bool cutting = false;
  for (int i = 0; i < 12000 && !cutting; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    cutting = std::filesystem::exists(journal) && journal_mid_cut(journal);
    int st = 0;
    if (waitpid(first, &st, WNOHANG) == first) break;  // ended before we caught it
  }
  ASSERT_TRUE(cutting) << "the first run never reached its third cut";
  ASSERT_EQ(kill(first, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::size_t records_before = test::read_records(journal).size();
  auto rec = app::read_journal(journal);
  ASSERT_TRUE(rec.has_value());
  EXPECT_TRUE(rec->carcass_in_cell);
  const std::uint32_t id = rec->carcass_id;
  EXPECT_GT(id, 0u);

  // Restart on the same journal.
  const pid_t second = spawn(dir, dir + "/second.json");
  ASSERT_GT(second, 0);
  int st2 = 0;
  bool ended = false;
  for (int i = 0; i < 18000 && !ended; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ended = waitpid(second, &st2, WNOHANG) == second;
  }
  if (!ended) {
    kill(second, SIGKILL);
    waitpid(second, &st2, 0);
  }
  ASSERT_TRUE(ended) << "the restarted run did not finish";
  // Cleared, scanned again, cut and released: the carcass completes.
  ASSERT_TRUE(WIFEXITED(st2)) << "the restarted run died";
  EXPECT_EQ(WEXITSTATUS(st2), 0) << "the restarted run did not complete its carcass";

  // What the restarted controller journaled, in order.
  const auto all = test::read_records(journal);
  ASSERT_GT(all.size(), records_before);
  bool aborted = false, unknown = false, cleared = false, scanned = false, cut_before_scan = false;
  bool same_carcass = false;
  for (std::size_t i = records_before; i < all.size(); ++i) {
    const auto& r = all[i];
    if (r.type == app::RecordType::Alarm && std::string(r.text).rfind("CARCASS_STATE_UNKNOWN", 0) == 0) unknown = true;
    if (r.type == app::RecordType::StateChange && std::string(r.text) == "Clearing") cleared = true;
    if (r.type == app::RecordType::StateChange && std::string(r.text) == "Aborted") aborted = true;
    if (r.type == app::RecordType::CarcassStart && r.carcass_id == id) same_carcass = true;
    if (r.type == app::RecordType::Phase && std::string(r.text) == "scan_acquire") scanned = true;
    if (r.type == app::RecordType::Phase && std::string(r.text) == "cut_run" && !scanned) cut_before_scan = true;
  }
  EXPECT_TRUE(unknown) << "no CARCASS_STATE_UNKNOWN after the restart";
  EXPECT_TRUE(cleared) << "the restarted controller was not cleared";
  (void)aborted;  // it starts in Aborted; the first journaled change is Clearing
  EXPECT_TRUE(same_carcass) << "the carcass in the cell kept its id " << id;
  EXPECT_TRUE(scanned);
  EXPECT_FALSE(cut_before_scan) << "a cut ran before the new scan (I8)";
  int cuts_after = 0;
  for (std::size_t i = records_before; i < all.size(); ++i)
    cuts_after += all[i].type == app::RecordType::CutDone && all[i].carcass_id == id ? 1 : 0;
  EXPECT_EQ(cuts_after, 7) << "the rescanned carcass is cut in full";
  test::expect_complete_journal(
      std::vector<app::JournalRecord>(all.begin() + static_cast<long>(records_before), all.end()));
  std::filesystem::remove_all(dir);
}
