// Status snapshot, its seqlock publisher and the atomically replaced file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "alloc_counter.hpp"
#include "app/status/status_file_reader.hpp"
#include "app/status/status_file_writer.hpp"
#include "app/status/status_json.hpp"
#include "app/status/status_publisher.hpp"
#include "temp_dir.hpp"

using namespace ovicut::app;
using ovicut::test::TempDir;

namespace {
StatusSnapshot sample(std::uint64_t i) {
  StatusSnapshot s;
  s.set_state("Execute");
  s.set_mode("production");
  s.set_phase("scan");
  s.carcass_id = static_cast<std::uint32_t>(i);
  s.add_alarm("PRESSURE_LOW");
  s.add_alarm("GUARD_OPEN");
  s.carcasses_completed = i;
  s.carcasses_aborted = i;
  s.cuts_done = i;
  s.alarms_raised = i;
  s.cycle_overruns = i;
  s.last_cycle_time_s = 41.25;
  s.uptime_s = 3600.5;
  s.compute_p99_us = 85;
  s.compute_max_us = 140.5;
  return s;
}

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

TEST(StatusSnapshot, FieldsAreBoundedAndAlarmsCapped) {
  StatusSnapshot s;
  s.set_state("AVeryLongStateNameIndeed");
  EXPECT_EQ(std::strlen(s.state), kStatusNameSize - 1);
  for (std::size_t i = 0; i < kStatusMaxAlarms; ++i) EXPECT_TRUE(s.add_alarm("ESTOP"));
  EXPECT_FALSE(s.add_alarm("ONE_TOO_MANY"));
  EXPECT_EQ(s.alarm_count, kStatusMaxAlarms);
}

TEST(StatusPublisher, ReadsBackWhatWasPublishedWithASequence) {
  StatusPublisher p;
  StatusSnapshot out;
  EXPECT_FALSE(p.read(out)) << "nothing published yet";
  p.publish(sample(3));
  p.publish(sample(4));
  ASSERT_TRUE(p.read(out));
  EXPECT_EQ(out.carcass_id, 4U);
  EXPECT_STREQ(out.state, "Execute");
  EXPECT_STREQ(out.alarms[1], "GUARD_OPEN");
  EXPECT_EQ(out.sequence, 2U);
  EXPECT_EQ(p.published(), 2U);
}

TEST(StatusPublisher, PublishAndReadAreAllocationFree) {
  if (!ovicut::test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  StatusPublisher p;
  StatusSnapshot s = sample(1);
  StatusSnapshot out;
  std::size_t allocs = 0;
  {
    ovicut::test::AllocScope scope;
    for (std::uint64_t i = 0; i < 5000; ++i) {
      s.carcass_id = static_cast<std::uint32_t>(i);
      s.set_phase(i % 2 ? "cut" : "scan");
      p.publish(s);
      p.read(out);
    }
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0U);
}

TEST(StatusPublisher, ReadersNeverSeeATornSnapshot) {
  StatusPublisher p;
  p.publish(sample(0));
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= 200000 && !done.load(); ++i) p.publish(sample(i));
    done = true;
  });
  std::size_t reads = 0;
  for (int k = 0; k < 200000 && !done.load(); ++k) {
    StatusSnapshot s;
    if (!p.read(s)) continue;
    ++reads;
    ASSERT_EQ(s.carcasses_completed, s.carcass_id);
    ASSERT_EQ(s.cycle_overruns, s.carcass_id);
    ASSERT_EQ(s.cuts_done, s.alarms_raised);
    ASSERT_EQ(s.sequence, s.carcass_id + 1);
  }
  done = true;
  writer.join();
  EXPECT_GT(reads, 0U);
}

TEST(StatusJson, FormatsTheDocumentedKeysAndParsesBack) {
  StatusMeta m{1234, 1'797'156'000'123'456'789LL, 200};
  StatusSnapshot s = sample(17);
  s.sequence = 9001;
  s.set_phase("sc\"an");
  char buf[kStatusJsonMax];
  const std::size_t n = format_status_json(s, m, buf, sizeof buf);
  ASSERT_GT(n, 0U);
  const std::string text(buf, n);
  EXPECT_EQ(text.back(), '\n');
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["state"], "Execute");
  EXPECT_EQ(j["phase"], "sc\"an");
  EXPECT_EQ(j["carcass_id"], 17);
  EXPECT_EQ(j["alarms"], nlohmann::json::array({"PRESSURE_LOW", "GUARD_OPEN"}));
  EXPECT_EQ(j["counters"]["cuts_done"], 17);
  EXPECT_DOUBLE_EQ(j["compute_us"]["max"].get<double>(), 140.5);
  EXPECT_EQ(j["written_at"], "2026-12-13T10:00:00.123456789Z");
  auto back = parse_status_json(text, "test");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(back->snapshot.carcass_id, 17U);
  EXPECT_EQ(back->snapshot.alarm_count, 2U);
  EXPECT_EQ(back->snapshot.sequence, 9001U);
  EXPECT_DOUBLE_EQ(back->snapshot.last_cycle_time_s, 41.25);
  EXPECT_EQ(back->meta.pid, 1234);
  EXPECT_EQ(back->meta.written_wall_ns, m.written_wall_ns);
  // Non-finite numbers are JSON null, read back as 0.
  s.compute_max_us = std::numeric_limits<double>::infinity();
  const std::size_t k = format_status_json(s, m, buf, sizeof buf);
  EXPECT_NE(std::string(buf, k).find("\"max\":null"), std::string::npos);
}

TEST(StatusFile, MissingAndMalformedFilesAreTold) {
  TempDir d;
  auto missing = read_status_file(d.file("none"));
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().kind, StatusReadError::Missing);
  std::ofstream(d.file("bad")) << "{\"state\":\"Execute\"}";
  auto bad = read_status_file(d.file("bad"));
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().kind, StatusReadError::Malformed);
  EXPECT_NE(bad.error().message.find("missing key \"mode\""), std::string::npos) << bad.error().message;
}

TEST(StatusFile, WriterReplacesTheFileAtomically) {
  TempDir d;
  const std::string path = d.file("ovicut.status");
  StatusPublisher pub;
  pub.publish(sample(0));
  StatusFileWriter w(pub, path, std::chrono::milliseconds(1));
  std::string err;
  ASSERT_TRUE(w.start(&err)) << err;
  for (int i = 0; i < 2000 && w.writes() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_GT(w.writes(), 0U);

  std::atomic<bool> done{false};
  std::thread cycle([&] {
    for (std::uint64_t i = 1; !done.load() && i < 10'000'000; ++i) {
      pub.publish(sample(i));
      if (i % 64 == 0) std::this_thread::yield();
    }
  });
  std::uint64_t last_seq = 0;
  int changes = 0;
  for (int k = 0; k < 3000; ++k) {
    auto f = read_status_file(path);
    ASSERT_TRUE(f.has_value()) << "read " << k << ": " << f.error().message;
    ASSERT_EQ(f->snapshot.carcasses_completed, f->snapshot.carcass_id) << "a consistent snapshot";
    EXPECT_GE(f->snapshot.sequence, last_seq) << "never goes back";
    if (f->snapshot.sequence != last_seq) ++changes;
    last_seq = f->snapshot.sequence;
  }
  done = true;
  cycle.join();
  w.stop();
  EXPECT_GT(changes, 1) << "the file was rewritten while it was read";
  EXPECT_GT(w.writes(), 1U);
  EXPECT_EQ(w.errors(), 0U);
  EXPECT_FALSE(std::ifstream(path + ".tmp").good()) << "no temporary left behind";
}

TEST(StatusFile, WriteOnceIsAllocationFree) {
  if (!ovicut::test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  TempDir d;
  StatusPublisher pub;
  pub.publish(sample(5));
  StatusFileWriter w(pub, d.file("s"), std::chrono::milliseconds(200));
  ASSERT_TRUE(w.write_once());  // first open of the file outside the count
  std::size_t allocs = 0;
  {
    ovicut::test::AllocScope scope;
    for (int i = 0; i < 200; ++i) w.write_once();
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0U);
  EXPECT_EQ(w.errors(), 0U);
}

TEST(StatusFile, StopIsPromptAndWritesTheLastSnapshot) {
  TempDir d;
  StatusPublisher pub;
  pub.publish(sample(1));
  StatusFileWriter w(pub, d.file("s"), std::chrono::seconds(30));
  std::string err;
  ASSERT_TRUE(w.start(&err)) << err;
  pub.publish(sample(2));
  const auto t0 = std::chrono::steady_clock::now();
  w.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << "stop does not wait a period";
  auto f = read_status_file(d.file("s"));
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->snapshot.carcass_id, 2U);
  EXPECT_EQ(f->meta.pid, static_cast<std::int64_t>(::getpid()));
  EXPECT_EQ(f->meta.period_ms, 30000);
}

TEST(StatusFile, StartRefusesAFolderThatDoesNotExist) {
  StatusPublisher pub;
  StatusFileWriter w(pub, "/nonexistent-ovicut-dir/s");
  std::string err;
  EXPECT_FALSE(w.start(&err));
  EXPECT_NE(err.find("/nonexistent-ovicut-dir/s: cannot write the status file"), std::string::npos) << err;
}

TEST(StatusFile, LivenessFromPidAndAge) {
  StatusFile f;
  f.meta.pid = ::getpid();
  f.meta.period_ms = 200;
  f.meta.written_wall_ns = now_ns();
  std::string why;
  EXPECT_TRUE(status_is_live(f, now_ns(), &why)) << why;
  EXPECT_FALSE(status_is_live(f, f.meta.written_wall_ns + 10LL * 1'000'000'000, &why));
  EXPECT_NE(why.find("last written"), std::string::npos) << why;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  f.meta.pid = child;
  EXPECT_FALSE(status_is_live(f, now_ns(), &why));
  EXPECT_NE(why.find("has exited"), std::string::npos) << why;
}

TEST(StatusFile, PrintsOneThingPerLine) {
  StatusFile f;
  f.snapshot = sample(17);
  f.meta.pid = 42;
  f.meta.written_wall_ns = 1'797'156'000'000'000'000LL;
  std::ostringstream out;
  print_status(f, f.meta.written_wall_ns + 500'000'000, out);
  const std::string s = out.str();
  EXPECT_NE(s.find("state:      Execute (production)\n"), std::string::npos) << s;
  EXPECT_NE(s.find("carcass:    17\n"), std::string::npos) << s;
  EXPECT_NE(s.find("alarms:     PRESSURE_LOW, GUARD_OPEN\n"), std::string::npos) << s;
  EXPECT_NE(s.find("up 1h00m00s"), std::string::npos) << s;
  EXPECT_NE(s.find("(0.5 s ago) by pid 42"), std::string::npos) << s;
}

TEST(StatusJson, TheDocumentedExampleParses) {
  std::ifstream in(std::string(OVICUT_SOURCE_DIR) + "/docs/services.md");
  ASSERT_TRUE(in.good());
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    if (line.rfind("{\"state\":", 0) != 0) continue;
    found = true;
    auto f = parse_status_json(line, "docs/services.md");
    ASSERT_TRUE(f.has_value()) << f.error().message;
    EXPECT_EQ(f->snapshot.carcass_id, 17U);
    // And our own formatter writes exactly that text for it.
    char buf[kStatusJsonMax];
    const std::size_t n = format_status_json(f->snapshot, f->meta, buf, sizeof buf);
    EXPECT_EQ(std::string(buf, n), line + "\n");
  }
  EXPECT_TRUE(found);
}
