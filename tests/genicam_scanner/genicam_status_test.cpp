// The GenICam scanner's link counters in the status file: written by the
// JSON formatter, read back by `ovicut status`'s reader, and absent in a
// file of an older controller (read as 0).
#include <gtest/gtest.h>

#include <string>

#include "app/status/status_file_reader.hpp"
#include "app/status/status_json.hpp"

namespace ovicut::app {
namespace {

TEST(GenicamStatus, CountersRoundTrip) {
  StatusSnapshot s;
  s.set_state("Execute");
  s.scanner_resent_packets = 12;
  s.scanner_missing_packets = 3;
  s.scanner_reconnects = 2;
  StatusMeta m;
  m.pid = 42;
  m.written_wall_ns = 1'700'000'000'000'000'000;
  m.period_ms = 100;
  char buf[kStatusJsonMax];
  const std::size_t n = format_status_json(s, m, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  const std::string text(buf, n);
  EXPECT_NE(text.find("\"scanner_resent_packets\":12"), std::string::npos) << text;
  const auto f = parse_status_json(text, "t.json");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->snapshot.scanner_resent_packets, 12u);
  EXPECT_EQ(f->snapshot.scanner_missing_packets, 3u);
  EXPECT_EQ(f->snapshot.scanner_reconnects, 2u);
  // An older controller's file has none of the three keys.
  std::string old = text;
  const auto from = old.find(",\"scanner_resent_packets\"");
  const auto to = old.find('}', from);
  ASSERT_NE(from, std::string::npos);
  old.erase(from, to - from);
  const auto g = parse_status_json(old, "old.json");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->snapshot.scanner_resent_packets, 0u);
  EXPECT_EQ(g->snapshot.scanner_reconnects, 0u);
}

}  // namespace
}  // namespace ovicut::app
