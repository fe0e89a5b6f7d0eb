// The outbox on its own (no broker): order, acknowledgement, what a crash
// leaves, the bound and its alarm.
#include "app/mqtt/outbox.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/mqtt/mqtt_session.hpp"
#include "broker_rig.hpp"
#include "config/loader.hpp"

using ovicut::mqtt::Outbox;
using ovicut::mqtt::OutboxEntry;

namespace {
nlohmann::json msg(int id) { return {{"carcass_id", id}}; }
}  // namespace

TEST(MqttOutbox, NothingIsSentBeforeItIsSynced) {
  const std::string path = ovicut::test::make_temp_dir("outbox-sync") + "/o";
  Outbox o(path, 100, "a/alarms");
  ASSERT_TRUE(o.open(nullptr));
  ASSERT_TRUE(o.append("a/cycles", msg(1)));
  OutboxEntry e;
  EXPECT_FALSE(o.front(e)) << "a message is published only once it is on disk";
  o.sync();
  ASSERT_TRUE(o.front(e));
  EXPECT_EQ(e.seq, 1u);
  EXPECT_EQ(e.topic, "a/cycles");
  EXPECT_EQ(nlohmann::json::parse(e.payload)["seq"], 1);
}

TEST(MqttOutbox, AcknowledgedLeaveUnacknowledgedStayInOrderAcrossReopen) {
  const std::string path = ovicut::test::make_temp_dir("outbox-reopen") + "/o";
  {
    Outbox o(path, 100, "a/alarms");
    ASSERT_TRUE(o.open(nullptr));
    for (int i = 1; i <= 5; ++i) ASSERT_TRUE(o.append("a/cycles", msg(i)));
    o.sync();
    o.ack(1);
    o.ack(2);
    // No close(): as after a SIGKILL.
  }
  Outbox again(path, 100, "a/alarms");
  ASSERT_TRUE(again.open(nullptr));
  EXPECT_EQ(again.pending(), 3u);
  OutboxEntry e;
  ASSERT_TRUE(again.front(e));
  EXPECT_EQ(e.seq, 3u);
  again.ack(3);
  ASSERT_TRUE(again.front(e));
  EXPECT_EQ(e.seq, 4u);
  ASSERT_TRUE(again.append("a/cycles", msg(6)));
  again.sync();
  again.ack(4);
  again.ack(5);
  ASSERT_TRUE(again.front(e));
  EXPECT_EQ(e.seq, 6u) << "the sequence goes on after a restart, never reused";
}

TEST(MqttOutbox, ALineCutShortByACrashIsSkipped) {
  const std::string path = ovicut::test::make_temp_dir("outbox-torn") + "/o";
  {
    Outbox o(path, 100, "a/alarms");
    ASSERT_TRUE(o.open(nullptr));
    ASSERT_TRUE(o.append("a/cycles", msg(1)));
    o.sync();
  }
  std::ofstream(path, std::ios::app) << "E 2 a/cycles {\"carcass_id\":2,\"se";  // no newline
  Outbox again(path, 100, "a/alarms");
  ASSERT_TRUE(again.open(nullptr));
  EXPECT_EQ(again.pending(), 1u);
  EXPECT_EQ(again.next_seq(), 2u);
}

TEST(MqttOutbox, FullDropsNewRaisesAnAlarmAndClearsItWhenDrained) {
  const std::string path = ovicut::test::make_temp_dir("outbox-full") + "/o";
  Outbox o(path, 8, "a/alarms");
  ASSERT_TRUE(o.open(nullptr));
  int accepted = 0;
  for (int i = 1; i <= 12; ++i) accepted += o.append("a/cycles", msg(i)) ? 1 : 0;
  o.sync();
  EXPECT_EQ(accepted, 7);
  EXPECT_EQ(o.pending(), 8u) << "seven records and the alarm";
  EXPECT_EQ(o.dropped(), 5u);
  OutboxEntry e;
  std::vector<OutboxEntry> sent;
  while (o.front(e)) {
    sent.push_back(e);
    o.ack(e.seq);
  }
  // 7 records, the raised alarm, then (after draining to half) the cleared one.
  ASSERT_GE(sent.size(), 9u);
  const auto raised = nlohmann::json::parse(sent[7].payload);
  EXPECT_EQ(sent[7].topic, "a/alarms");
  EXPECT_EQ(raised["code"], "MQTT_OUTBOX_FULL");
  EXPECT_EQ(raised["event"], "raised");
  EXPECT_EQ(raised["first_dropped_seq"], 9);
  const auto cleared = nlohmann::json::parse(sent.back().payload);
  EXPECT_EQ(cleared["event"], "cleared");
  EXPECT_EQ(cleared["last_dropped_seq"], 13);
  for (std::size_t i = 1; i < sent.size(); ++i) EXPECT_GT(sent[i].seq, sent[i - 1].seq);
}

// A password others can read is refused at start-up, naming the key.
TEST(MqttSession, PasswordFileReadableByOthersIsRefused) {
  const std::string dir = ovicut::test::make_temp_dir("session-pw");
  const std::string pw = dir + "/mqtt.password";
  std::ofstream(pw) << "secret\n";
  std::filesystem::permissions(pw, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                       std::filesystem::perms::others_read);
  auto cfg = ovicut::config::load_embedded_sim();
  cfg.mqtt.broker = "127.0.0.1:1";
  cfg.mqtt.site = cfg.mqtt.area = cfg.mqtt.line = cfg.mqtt.cell = "x";
  cfg.mqtt.username = "cell";
  cfg.mqtt.password_file = pw;
  try {
    (void)ovicut::mqtt::MqttSession::create(cfg, dir + "/ovicut.journal", "");
    ADD_FAILURE() << "accepted a password file of mode 0604";
  } catch (const ovicut::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mqtt.password_file"), std::string::npos) << e.what();
  }
  std::filesystem::permissions(pw, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_NE(ovicut::mqtt::MqttSession::create(cfg, dir + "/ovicut.journal", ""), nullptr);
  cfg.mqtt.broker.clear();
  EXPECT_EQ(ovicut::mqtt::MqttSession::create(cfg, dir + "/ovicut.journal", ""), nullptr) << "no broker: off";
}
