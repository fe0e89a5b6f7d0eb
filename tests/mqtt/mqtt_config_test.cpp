// [mqtt] in the strict loader: off by default, refusals name the key.
#include <gtest/gtest.h>

#include <string>

#include "config/loader.hpp"

using namespace ovicut;

namespace {
config::CellConfig load_with(const std::string& mqtt) {
  return config::load_string(std::string(config::embedded_sim_toml()) + "\n[mqtt]\n" + mqtt, "cell.toml");
}
std::string refusal(const std::string& mqtt) {
  try {
    (void)load_with(mqtt);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MqttConfig, ShippedFileHasItOff) { EXPECT_TRUE(config::load_embedded_sim().mqtt.broker.empty()); }

TEST(MqttConfig, FullSectionLoads) {
  const auto c = load_with(
      "broker = \"broker.plant:8883\"\nsite = \"s\"\narea = \"a\"\nline = \"l\"\ncell = \"c\"\n"
      "keepalive_s = 10\nprotocol = \"5\"\noutbox_max_records = 500\nusername = \"u\"\n"
      "password_file = \"/etc/ovicut/mqtt.pw\"\nca_file = \"ca.pem\"\ncert_file = \"c.pem\"\nkey_file = \"k.pem\"\n");
  EXPECT_EQ(c.mqtt.broker, "broker.plant:8883");
  EXPECT_EQ(c.mqtt.client_id, "ovicut-s-a-l-c");
  EXPECT_EQ(c.mqtt.protocol, 5);
  EXPECT_EQ(c.mqtt.keepalive_s, 10);
  EXPECT_EQ(c.mqtt.outbox_max_records, 500);
}

TEST(MqttConfig, NoBrokerIsOffAndStillStrict) {
  EXPECT_TRUE(load_with("site = \"s\"\n").mqtt.broker.empty());
  EXPECT_NE(refusal("brokr = \"h:1\"\n").find("brokr"), std::string::npos);
}

TEST(MqttConfig, RefusalsNameTheKey) {
  const std::string names = "site = \"s\"\narea = \"a\"\nline = \"l\"\ncell = \"c\"\n";
  EXPECT_NE(refusal("broker = \"nohost\"\n" + names).find("mqtt.broker"), std::string::npos);
  EXPECT_NE(refusal("broker = \"h:0\"\n" + names).find("mqtt.broker"), std::string::npos);
  EXPECT_NE(refusal("broker = \"h:1883\"\nsite = \"s\"\narea = \"a\"\nline = \"l\"\n").find("mqtt.cell"),
            std::string::npos);
  EXPECT_NE(
      refusal("broker = \"h:1883\"\nsite = \"s/x\"\narea = \"a\"\nline = \"l\"\ncell = \"c\"\n").find("mqtt.site"),
      std::string::npos);
  EXPECT_NE(refusal("broker = \"h:1883\"\n" + names + "keepalive_s = 1\n").find("mqtt.keepalive_s"), std::string::npos);
  EXPECT_NE(refusal("broker = \"h:1883\"\n" + names + "protocol = \"3\"\n").find("mqtt.protocol"), std::string::npos);
  EXPECT_NE(refusal("broker = \"h:1883\"\n" + names + "cert_file = \"c.pem\"\n").find("mqtt.cert_file"),
            std::string::npos);
  EXPECT_NE(refusal("broker = \"h:1883\"\n" + names + "password_file = \"p\"\n").find("mqtt.password_file"),
            std::string::npos);
}
