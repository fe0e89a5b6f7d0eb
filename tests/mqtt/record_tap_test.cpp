// The journal's records into outbox messages (RecordTap), and the alarm
// clears the publisher reads from the status, without a broker.
#include "app/mqtt/record_tap.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/control/control_request.hpp"
#include "app/mqtt/publisher.hpp"
#include "app/safety/alarms.hpp"
#include "broker_rig.hpp"

using namespace ovicut;

namespace {
app::JournalRecord rec(app::RecordType t, std::uint32_t carcass, std::int64_t mono_ms, const char* text = "") {
  app::JournalRecord r;
  r.type = t;
  r.carcass_id = carcass;
  r.mono_ns = mono_ms * 1'000'000;
  r.wall_ns = 1'797'600'000'000'000'000 + r.mono_ns;
  r.set_text(text);
  return r;
}

std::vector<nlohmann::json> drain(mqtt::Outbox& o, std::vector<std::string>* topics = nullptr) {
  std::vector<nlohmann::json> out;
  mqtt::OutboxEntry e;
  while (o.front(e)) {
    out.push_back(nlohmann::json::parse(e.payload));
    if (topics) topics->push_back(e.topic);
    o.ack(e.seq);
  }
  return out;
}
}  // namespace

TEST(MqttRecordTap, OneCycleRecordPerCarcassAndAlarmEvents) {
  const std::string dir = test::make_temp_dir("tap");
  mqtt::Outbox o(dir + "/o", 100, "p/alarms");
  ASSERT_TRUE(o.open(nullptr));
  config::MqttConfig m;
  m.site = "p";
  m.area = "a";
  m.line = "l";
  m.cell = "c";
  const auto topics = mqtt::Topics::of(m);
  mqtt::RecordTap tap(o, topics, "2026-12-01T00:00:00Z");
  tap.on_record(rec(app::RecordType::CarcassStart, 7, 1000));
  tap.on_record(rec(app::RecordType::Phase, 7, 1000, "clamp"));
  tap.on_record(rec(app::RecordType::Phase, 7, 1500, "scan_move"));
  auto plan = rec(app::RecordType::Plan, 7, 0, "z_neck=407.1 z_foreleg=534.6 z_hindleg=1364.8 812ms");
  plan.a = 7;
  plan.b = 12000;
  tap.on_record(plan);
  auto alarm = rec(app::RecordType::Alarm, 7, 2000, "PRESSURE_LOW rule=I7");
  alarm.code = static_cast<std::uint16_t>(app::AlarmCode::PressureLow);
  tap.on_record(alarm);
  auto ack = rec(app::RecordType::Command, 7, 2100, "Acknowledge PRESSURE_LOW from hmi 127.0.0.1:4000: accepted");
  ack.code = static_cast<std::uint16_t>(app::ControlCommand::Acknowledge);
  ack.a = 1;
  tap.on_record(ack);
  auto cut = rec(app::RecordType::CutDone, 7, 2500);
  cut.a = 3;
  tap.on_record(cut);
  auto end = rec(app::RecordType::CarcassEnd, 7, 4000, "completed");
  end.a = 1;
  end.b = 1;
  tap.on_record(end);
  tap.on_record(rec(app::RecordType::Phase, 7, 4100, "wait_carcass"));  // after the end: no record
  tap.on_synced();
  std::vector<std::string> t;
  const auto msgs = drain(o, &t);
  ASSERT_EQ(msgs.size(), 3u);
  EXPECT_EQ(t[0], "p/a/l/c/alarms");
  EXPECT_EQ(msgs[0]["event"], "raised");
  EXPECT_EQ(msgs[0]["code"], "PRESSURE_LOW");
  EXPECT_EQ(msgs[0]["rule"], "I7");
  EXPECT_EQ(msgs[0]["reason"], "");
  EXPECT_EQ(msgs[1]["event"], "acknowledged");
  EXPECT_EQ(msgs[1]["code"], "PRESSURE_LOW");
  EXPECT_EQ(t[2], "p/a/l/c/cycles");
  const auto& c = msgs[2];
  EXPECT_EQ(c["carcass_id"], 7);
  EXPECT_EQ(c["result"], "completed");
  EXPECT_DOUBLE_EQ(c["cycle_time_s"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(c["phase_times_s"]["clamp"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(c["phase_times_s"]["scan_move"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(c["landmarks"]["z_neck_mm"].get<double>(), 407.1);
  EXPECT_EQ(c["plan"]["cuts_planned"], 7);
  EXPECT_EQ(c["plan"]["points_used"], 12000);
  EXPECT_EQ(c["cuts"], nlohmann::json::array({3}));
  EXPECT_EQ(c["calibration_date"], "2026-12-01T00:00:00Z");
  EXPECT_EQ(c["seq"], 3);
}

// The device's reason between the code and the rule, each part optional:
// the journal writes "CODE: reason rule=ID" (cell_journal.cpp).
TEST(MqttRecordTap, AlarmCarriesTheDevicesReason) {
  const std::string dir = test::make_temp_dir("tap-reason");
  mqtt::Outbox o(dir + "/o", 100, "p/alarms");
  ASSERT_TRUE(o.open(nullptr));
  config::MqttConfig m;
  m.site = "p";
  m.area = "a";
  m.line = "l";
  m.cell = "c";
  const auto topics = mqtt::Topics::of(m);
  mqtt::RecordTap tap(o, topics, "2026-12-01T00:00:00Z");
  const char* texts[] = {"SCAN_FAILED: incomplete frame: 3 of 137 packets missing",
                         "CLAMP_TIMEOUT: clamp 2: no end switch rule=I7", "GUARD_OPEN rule=I1"};
  for (const char* t : texts) {
    auto a = rec(app::RecordType::Alarm, 3, 1000, t);
    a.code = static_cast<std::uint16_t>(app::AlarmCode::ScanFailed);
    tap.on_record(a);
  }
  tap.on_synced();  // published once the journal has them on disk
  const auto msgs = drain(o);
  ASSERT_EQ(msgs.size(), 3u);
  EXPECT_EQ(msgs[0]["reason"], "incomplete frame: 3 of 137 packets missing");
  EXPECT_EQ(msgs[0]["rule"], "");
  EXPECT_EQ(msgs[1]["reason"], "clamp 2: no end switch");
  EXPECT_EQ(msgs[1]["rule"], "I7");
  EXPECT_EQ(msgs[2]["reason"], "");
  EXPECT_EQ(msgs[2]["rule"], "I1");
}

// An alarm the status listed and lists no more: "cleared" into the outbox,
// even with no broker to send it to (it waits there).
TEST(MqttPublisher, AlarmGoneFromTheStatusIsCleared) {
  const std::string dir = test::make_temp_dir("clear");
  mqtt::Outbox o(dir + "/o", 100, "p/a/l/c/alarms");
  ASSERT_TRUE(o.open(nullptr));
  config::MqttConfig m;
  m.broker = "127.0.0.1:" + std::to_string(test::free_loopback_port());  // refused
  m.site = "p";
  m.area = "a";
  m.line = "l";
  m.cell = "c";
  m.client_id = "clear-test";
  const auto topics = mqtt::Topics::of(m);
  app::StatusPublisher status;
  app::StatusSnapshot s;
  s.carcass_id = 4;
  s.add_alarm("PRESSURE_LOW");
  status.publish(s);
  mqtt::Publisher p(m, "", o, topics, "{}");
  ASSERT_TRUE(p.start(&status, nullptr));
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // read at least once
  s.clear_alarms();
  status.publish(s);
  for (int i = 0; i < 100 && o.pending() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  p.stop(std::chrono::milliseconds(0));
  const auto msgs = drain(o);
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(msgs[0]["event"], "cleared");
  EXPECT_EQ(msgs[0]["code"], "PRESSURE_LOW");
  EXPECT_EQ(msgs[0]["carcass_id"], 4);
}
