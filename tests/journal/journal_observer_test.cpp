// JournalObserver's alarm record text: "CODE", "CODE: reason" (what the device
// said, e.g. a failed scan's cause), "CODE rule=ID" (an interlock), the rule
// always last because the MQTT tap reads it to the end of the text.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/cell/cell_journal.hpp"
#include "app/journal/journal.hpp"
#include "temp_dir.hpp"

namespace ovicut::app {
namespace {

struct Collect final : JournalTap {
  std::vector<std::string> alarms;
  void on_record(const JournalRecord& r) override {
    if (r.type == RecordType::Alarm) alarms.emplace_back(r.text);
  }
  void on_synced() override {}
};

TEST(JournalObserver, AlarmTextCarriesTheReasonAndTheRuleLast) {
  test::TempDir dir;
  Journal journal(dir.file("j.journal"));
  journal.set_names(cell_journal_names());
  Collect tap;
  journal.set_tap(&tap);
  std::string err;
  ASSERT_TRUE(journal.open(&err)) << err;
  JournalObserver obs(journal, nullptr);
  obs.on_alarm(Alarm{AlarmCode::ScanFailed, 1000, 3, 22}, "", "incomplete frame: missing packets");
  obs.on_alarm(Alarm{AlarmCode::PressureLow, 2000, 3, 0}, "I7", "");
  obs.on_alarm(Alarm{AlarmCode::ScanFailed, 3000, 3, 4}, "", "");
  obs.on_alarm(Alarm{AlarmCode::ScanFailed, 4000, 3, 5}, "I9", "why");
  obs.on_alarm(Alarm{AlarmCode::ScanFailed, 5000, 3, 6}, nullptr, nullptr);
  journal.close();
  ASSERT_EQ(tap.alarms.size(), 5u);
  EXPECT_EQ(tap.alarms[0], "SCAN_FAILED: incomplete frame: missing packets");
  EXPECT_EQ(tap.alarms[1], "PRESSURE_LOW rule=I7");
  EXPECT_EQ(tap.alarms[2], "SCAN_FAILED");
  EXPECT_EQ(tap.alarms[3], "SCAN_FAILED: why rule=I9");
  EXPECT_EQ(tap.alarms[4], "SCAN_FAILED");
}

TEST(JournalObserver, ALongReasonIsCutToTheRecordNotOverrun) {
  test::TempDir dir;
  Journal journal(dir.file("j.journal"));
  journal.set_names(cell_journal_names());
  Collect tap;
  journal.set_tap(&tap);
  ASSERT_TRUE(journal.open(nullptr));
  JournalObserver obs(journal, nullptr);
  const std::string reason(300, 'x');
  obs.on_alarm(Alarm{AlarmCode::ScanFailed, 1000, 1, 0}, "", reason.c_str());
  journal.close();
  ASSERT_EQ(tap.alarms.size(), 1u);
  EXPECT_EQ(tap.alarms[0].size(), kJournalTextSize - 1);
  EXPECT_EQ(tap.alarms[0].rfind("SCAN_FAILED: xxx", 0), 0u);
}

}  // namespace
}  // namespace ovicut::app
