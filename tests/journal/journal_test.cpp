// The journal: format, round trip, torn and corrupt lines, allocation-free
// append, many records with fsync under load.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "app/journal/journal.hpp"
#include "app/journal/journal_format.hpp"
#include "app/journal/journal_reader.hpp"
#include "temp_dir.hpp"

using namespace ovicut::app;
using ovicut::test::TempDir;

namespace {
const char* const kStates[] = {"Stopped", "Resetting", "Idle", "Starting", "Execute", "Completing"};
const char* const kPhases[] = {"none", "carcass_id", "clamp", "scan", "plan", "cut"};
const JournalNames kNames{kStates, 6, kPhases, 6};

JournalRecord rec(RecordType t, std::uint32_t carcass, std::uint8_t phase, std::int32_t a, const char* text) {
  JournalRecord r;
  r.type = t;
  r.carcass_id = carcass;
  r.state = 4;
  r.phase = phase;
  r.code = static_cast<std::uint16_t>(a % 7);
  r.a = a;
  r.b = -a;
  r.mono_ns = 1'000'000LL * a;
  r.wall_ns = 1'797'156'000'123'456'789LL + a;
  r.set_text(text);
  return r;
}

bool same(const JournalRecord& x, const JournalRecord& y) {
  return x.type == y.type && x.state == y.state && x.phase == y.phase && x.code == y.code &&
         x.carcass_id == y.carcass_id && x.wall_ns == y.wall_ns && x.mono_ns == y.mono_ns && x.a == y.a && x.b == y.b &&
         std::strcmp(x.text, y.text) == 0;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<JournalRecord> read_all(const std::string& p, JournalScan* scan = nullptr) {
  std::vector<JournalRecord> v;
  auto s = for_each_journal_record(p, [&](const JournalRecord& r, std::size_t) { v.push_back(r); });
  EXPECT_TRUE(s.has_value());
  if (s && scan) *scan = *s;
  return v;
}

void write_journal(const std::string& p, const std::vector<JournalRecord>& rs) {
  Journal j(p);
  j.set_names(kNames);
  std::string err;
  ASSERT_TRUE(j.open(&err)) << err;
  for (const auto& r : rs) ASSERT_TRUE(j.append(r));
  j.close();
}
}  // namespace

TEST(JournalFormat, Crc32IsTheIeeeCheckValue) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926U);
  EXPECT_EQ(crc32("6789", 4, crc32("12345", 5)), 0xCBF43926U);
}

TEST(JournalFormat, UtcTimeStampsRoundTrip) {
  char b[32];
  ASSERT_EQ(format_utc_ns(0, b, sizeof b), 30U);
  EXPECT_EQ(std::string(b, 30), "1970-01-01T00:00:00.000000000Z");
  // 2026-12-13T10:00:00.123456789Z
  const std::int64_t t = 1'797'156'000'123'456'789LL;
  ASSERT_EQ(format_utc_ns(t, b, sizeof b), 30U);
  EXPECT_EQ(std::string(b, 30), "2026-12-13T10:00:00.123456789Z");
  std::int64_t back = 0;
  ASSERT_TRUE(parse_utc_ns(std::string_view(b, 30), back));
  EXPECT_EQ(back, t);
  // Leap day and a year end.
  for (std::int64_t s : {951782400LL /*2000-02-29*/, 1704067199LL /*2023-12-31T23:59:59*/}) {
    format_utc_ns(s * 1'000'000'000, b, sizeof b);
    ASSERT_TRUE(parse_utc_ns(std::string_view(b, 30), back));
    EXPECT_EQ(back, s * 1'000'000'000);
  }
  EXPECT_FALSE(parse_utc_ns("2026-13-13T10:00:00.123456789Z", back));
  // Fuzz finding (tests/fuzz/corpus/fuzz_journal/regress_year_1013.txt): a
  // year before 1970 or past int64 ns overflowed; now refused, and the
  // extremes that fit read back.
  EXPECT_FALSE(parse_utc_ns("1013-12-13T10:00:02.000000000Z", back));
  EXPECT_FALSE(parse_utc_ns("1969-12-31T23:59:59.999999999Z", back));
  EXPECT_FALSE(parse_utc_ns("9999-12-31T23:59:59.999999999Z", back));
  ASSERT_TRUE(parse_utc_ns("2261-12-31T23:59:59.999999999Z", back));
  format_utc_ns(back, b, sizeof b);
  EXPECT_EQ(std::string(b, 30), "2261-12-31T23:59:59.999999999Z");
}

TEST(JournalFormat, LineShapeIsHumanReadableAndChecked) {
  JournalRecord r = rec(RecordType::Phase, 17, 3, 0, "scan");
  r.mono_ns = 5'000'000;
  r.wall_ns = 1'797'156'000'123'456'789LL;
  char buf[kJournalLineMax];
  const std::size_t n = format_journal_line(r, kNames, buf, sizeof buf);
  ASSERT_GT(n, 0U);
  const std::string line(buf, n);
  const std::string body =
      "2026-12-13T10:00:00.123456789Z mono=5000000 carcass=17 type=phase state=4:Execute phase=3:scan "
      "code=0 a=0 b=0 text=\"scan\"";
  ASSERT_EQ(line.substr(0, body.size()), body);
  char crc[9];
  std::snprintf(crc, sizeof crc, "%08x", crc32(body.data(), body.size()));
  EXPECT_EQ(line.substr(body.size()), std::string(" crc=") + crc + "\n");
  JournalRecord back;
  ASSERT_TRUE(parse_journal_line(std::string_view(line).substr(0, n - 1), back));
  EXPECT_TRUE(same(back, r));
  // Without name tables only the index is written; it parses the same.
  const std::size_t m = format_journal_line(r, JournalNames{}, buf, sizeof buf);
  EXPECT_NE(std::string(buf, m).find("state=4 phase=3 "), std::string::npos);
  ASSERT_TRUE(parse_journal_line(std::string_view(buf, m - 1), back));
  EXPECT_TRUE(same(back, r));
  // One changed byte anywhere fails the CRC.
  std::string bad = line.substr(0, n - 1);
  bad[40] = bad[40] == '1' ? '2' : '1';
  EXPECT_FALSE(parse_journal_line(bad, back));
}

TEST(JournalFormat, TextWithQuotesControlAndHighBytesRoundTrips) {
  JournalRecord r = rec(RecordType::Alarm, 3, 2, 9, "");
  const char text[] = "say \"hi\" \\ back\nnew\tline \x01\xff end";
  r.set_text(text);
  char buf[kJournalLineMax];
  const std::size_t n = format_journal_line(r, kNames, buf, sizeof buf);
  const std::string line(buf, n);
  EXPECT_EQ(line.find('\n'), n - 1) << "exactly one newline, at the end";
  JournalRecord back;
  ASSERT_TRUE(parse_journal_line(std::string_view(line).substr(0, n - 1), back));
  EXPECT_STREQ(back.text, text);
  // A text filling all 95 bytes with bytes that escape to 4 characters fits.
  char worst[kJournalTextSize];
  std::memset(worst, 0x01, sizeof worst - 1);
  worst[sizeof worst - 1] = '\0';
  r.set_text(worst);
  ASSERT_GT(format_journal_line(r, kNames, buf, sizeof buf), 0U);
}

TEST(Journal, RoundTripKeepsEveryField) {
  TempDir d;
  const std::string p = d.file("cell.journal");
  std::vector<JournalRecord> rs;
  rs.push_back(rec(RecordType::Startup, 0, 0, 1, "ovicut 0.1 start"));
  rs.push_back(rec(RecordType::CarcassStart, 17, 1, 2, "carcass 17"));
  rs.push_back(rec(RecordType::Phase, 17, 3, 3, "scan"));
  rs.push_back(rec(RecordType::Plan, 17, 4, 7, "7 cuts, 181234 points"));
  rs.push_back(rec(RecordType::CutDone, 17, 5, 4, "cut 4"));
  rs.push_back(rec(RecordType::Alarm, 17, 5, 5, "PRESSURE_LOW"));
  rs.push_back(rec(RecordType::AlarmCleared, 17, 5, 6, "PRESSURE_LOW"));
  rs.push_back(rec(RecordType::CarcassEnd, 17, 5, 8, "completed"));
  rs.push_back(rec(RecordType::Calibration, 0, 0, 9, "saved calib.json"));
  rs.push_back(rec(RecordType::ModeChange, 0, 0, 10, "calibration"));
  rs.push_back(rec(RecordType::StateChange, 0, 0, 11, "Idle"));
  write_journal(p, rs);

  JournalScan scan;
  const auto back = read_all(p, &scan);
  EXPECT_EQ(scan.records, rs.size());
  EXPECT_EQ(scan.skipped, 0U);
  ASSERT_EQ(back.size(), rs.size());
  for (std::size_t i = 0; i < rs.size(); ++i) EXPECT_TRUE(same(back[i], rs[i])) << "record " << i;

  const std::string text = slurp(p);
  EXPECT_NE(text.find(" carcass=17 type=phase state=4:Execute phase=3:scan "), std::string::npos) << text;
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640U);

  // Reopening appends after the existing records.
  write_journal(p, {rec(RecordType::Startup, 0, 0, 12, "again")});
  EXPECT_EQ(read_all(p).size(), rs.size() + 1);
}

TEST(Journal, AppendStampsWallTimeWhenZero) {
  TempDir d;
  JournalRecord r = rec(RecordType::Startup, 0, 0, 1, "x");
  r.wall_ns = 0;
  const auto before = static_cast<std::int64_t>(std::time(nullptr)) * 1'000'000'000;
  write_journal(d.file("j"), {r});
  const auto back = read_all(d.file("j"));
  ASSERT_EQ(back.size(), 1U);
  EXPECT_GE(back[0].wall_ns, before);
  EXPECT_LT(back[0].wall_ns, before + 60LL * 1'000'000'000);
}

TEST(Journal, SyncMakesRecordsDurableBeforeClose) {
  TempDir d;
  const std::string p = d.file("j");
  Journal j(p);
  std::string err;
  ASSERT_TRUE(j.open(&err)) << err;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(j.append(rec(RecordType::Phase, 1, 2, i, "clamp")));
  j.request_sync();
  ASSERT_TRUE(j.wait_synced(std::chrono::seconds(5)));
  EXPECT_GE(j.syncs(), 1U);
  EXPECT_EQ(read_all(p).size(), 5U) << "records are on disk while the journal is still open";
  j.close();
}

TEST(Journal, TruncatedLastLineIsSkippedAndTheNextRecordStandsAlone) {
  TempDir d;
  const std::string p = d.file("j");
  std::vector<JournalRecord> rs;
  for (int i = 0; i < 10; ++i) rs.push_back(rec(RecordType::Phase, 5, 3, i, "scan"));
  write_journal(p, rs);
  const auto size = static_cast<off_t>(slurp(p).size());
  ASSERT_EQ(::truncate(p.c_str(), size - 20), 0);  // the crash cut the last line short

  JournalScan scan;
  auto back = read_all(p, &scan);
  EXPECT_EQ(scan.records, 9U);
  EXPECT_EQ(scan.skipped, 1U);
  EXPECT_EQ(scan.first_skipped_line, 10U);
  ASSERT_EQ(back.size(), 9U);
  EXPECT_EQ(back.back().a, 8);

  // Also cut at the newline only: the line is whole but unterminated: skipped.
  write_journal(p, {rec(RecordType::Phase, 5, 4, 100, "plan")});
  back = read_all(p, &scan);
  EXPECT_EQ(scan.records, 10U) << "the record after the torn line is intact";
  EXPECT_EQ(scan.skipped, 1U);
  EXPECT_EQ(back.back().a, 100);
  const auto size2 = static_cast<off_t>(slurp(p).size());
  ASSERT_EQ(::truncate(p.c_str(), size2 - 1), 0);
  read_all(p, &scan);
  EXPECT_EQ(scan.records, 9U);
  EXPECT_EQ(scan.skipped, 2U);
}

TEST(Journal, CorruptCrcOrBodyIsSkippedAndCounted) {
  TempDir d;
  const std::string p = d.file("j");
  std::vector<JournalRecord> rs;
  for (int i = 0; i < 6; ++i) rs.push_back(rec(RecordType::CutDone, 9, 5, i, "cut"));
  write_journal(p, rs);
  std::string text = slurp(p);
  // Line 3: change one digit of its CRC. Line 5: change a byte of its body.
  std::size_t pos = 0;
  for (int line = 1; line < 3; ++line) pos = text.find('\n', pos) + 1;
  const std::size_t crc_at = text.find(" crc=", pos) + 5;
  text[crc_at] = text[crc_at] == '0' ? '1' : '0';
  for (int line = 3; line < 5; ++line) pos = text.find('\n', pos) + 1;
  const std::size_t a_at = text.find(" a=", pos) + 3;
  text[a_at] = '7';
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;

  JournalScan scan;
  const auto back = read_all(p, &scan);
  EXPECT_EQ(scan.records, 4U);
  EXPECT_EQ(scan.skipped, 2U);
  EXPECT_EQ(scan.first_skipped_line, 3U);
  ASSERT_EQ(back.size(), 4U);
  EXPECT_EQ(back[0].a, 0);
  EXPECT_EQ(back[1].a, 1);
  EXPECT_EQ(back[2].a, 3);
  EXPECT_EQ(back[3].a, 5);
}

TEST(Journal, AppendWhenClosedIsRefusedAndCounted) {
  TempDir d;
  Journal j(d.file("j"));
  EXPECT_FALSE(j.append(rec(RecordType::Phase, 1, 1, 1, "x")));
  EXPECT_EQ(j.dropped(), 1U);
  std::string err;
  Journal bad("/nonexistent-dir-ovicut/j");
  EXPECT_FALSE(bad.open(&err));
  EXPECT_NE(err.find("/nonexistent-dir-ovicut/j: cannot open the journal"), std::string::npos) << err;
}

TEST(Journal, AppendAndRequestSyncAreAllocationFree) {
  if (!ovicut::test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  TempDir d;
  Journal j(d.file("j"), 4096);
  j.set_names(kNames);
  std::string err;
  ASSERT_TRUE(j.open(&err)) << err;
  const JournalRecord r = rec(RecordType::Phase, 17, 3, 1, "scan");
  JournalRecord stamped = r;
  stamped.wall_ns = 0;
  std::size_t allocs = 0;
  {
    ovicut::test::AllocScope scope;
    for (int i = 0; i < 2000; ++i) {
      j.append(i % 2 ? r : stamped);
      if (i % 100 == 0) j.request_sync();
    }
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0U) << "the cycle's side (and the writer, counted process-wide) must not allocate";
  j.close();
  EXPECT_EQ(j.written() + j.dropped(), 2000U);
}

TEST(Journal, ManyRecordsWithFsyncUnderLoad) {
  TempDir d;
  const std::string p = d.file("j");
  constexpr int kRecords = 30000;
  Journal j(p, 256);  // a small queue: the producer outruns the writer
  j.set_names(kNames);
  std::string err;
  ASSERT_TRUE(j.open(&err)) << err;
  std::size_t refused = 0;
  for (int i = 0; i < kRecords; ++i) {
    const JournalRecord r = rec(RecordType::Phase, static_cast<std::uint32_t>(i / 20 + 1),
                                static_cast<std::uint8_t>(i % 6), i, "phase change under load");
    for (int tries = 0; !j.append(r); ++tries) {  // back-pressure: the test (not a cycle) retries
      ++refused;
      ASSERT_LT(tries, 200000) << "writer stalled";
      std::this_thread::yield();
    }
    if (i % 20 == 0) j.request_sync();
  }
  j.close();
  EXPECT_EQ(j.written(), static_cast<std::uint64_t>(kRecords));
  EXPECT_EQ(j.dropped(), refused);
  EXPECT_GE(j.syncs(), 1U);
  EXPECT_EQ(j.write_errors(), 0U);
  JournalScan scan;
  const auto back = read_all(p, &scan);
  EXPECT_EQ(scan.skipped, 0U);
  ASSERT_EQ(back.size(), static_cast<std::size_t>(kRecords));
  for (int i = 0; i < kRecords; ++i) ASSERT_EQ(back[static_cast<std::size_t>(i)].a, i) << "order kept";
}

TEST(JournalFormat, TheDocumentedExampleLinesAreValidRecords) {
  std::ifstream in(std::string(OVICUT_SOURCE_DIR) + "/docs/services.md");
  ASSERT_TRUE(in.good()) << "docs/services.md";
  std::string line;
  while (std::getline(in, line) && line.find("<!-- journal-example") == std::string::npos) {
  }
  ASSERT_TRUE(std::getline(in, line));
  ASSERT_EQ(line, "```text");
  int n = 0;
  while (std::getline(in, line) && line != "```") {
    JournalRecord r;
    EXPECT_TRUE(parse_journal_line(line, r)) << line;
    char buf[kJournalLineMax];
    const std::size_t len = format_journal_line(r, kNames, buf, sizeof buf);
    EXPECT_EQ(std::string(buf, len).substr(0, 30), line.substr(0, 30));
    ++n;
  }
  EXPECT_GE(n, 5);
}
