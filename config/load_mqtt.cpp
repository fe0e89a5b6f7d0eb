// [mqtt]: plant data to the line's broker (docs/mqtt.md). Every key optional;
// without `broker` the publisher is off and the other keys are still checked,
// so a misspelt key is refused even in a file that has MQTT off.
#include <string>

#include "config/load_sections.hpp"

namespace ovicut::config::detail {
namespace {

// A topic level: ISA-95 names end up in topics, where '/', '+', '#' and
// blanks would change the topic's meaning or break the outbox's line form.
bool topic_level_ok(const std::string& v, std::string* why) {
  if (v.empty()) {
    *why = "is empty (expected a name such as \"plant1\")";
    return false;
  }
  for (char c : v) {
    if (c == '/' || c == '+' || c == '#' || c <= ' ' || c > '~') {
      *why = "\"" + v + "\" has '/', '+', '#', a blank or a non-ASCII character (expected e.g. \"line-2\")";
      return false;
    }
  }
  return true;
}

bool broker_ok(const std::string& b, std::string* why) {
  const auto colon = b.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    *why = "\"" + b + "\" is not HOST:PORT (expected e.g. \"broker.plant:1883\")";
    return false;
  }
  for (std::size_t i = 0; i < colon; ++i) {
    if (b[i] <= ' ' || b[i] > '~') {
      *why = "\"" + b + "\": the host has a blank or a non-ASCII character";
      return false;
    }
  }
  const std::string p = b.substr(colon + 1);
  int v = 0;
  bool digits = !p.empty() && p.size() <= 5;
  for (char c : p) {
    digits = digits && c >= '0' && c <= '9';
    if (digits) v = v * 10 + (c - '0');
  }
  if (!digits || v < 1 || v > 65535) {
    *why = "\"" + b + "\": the port is not a number 1..65535";
    return false;
  }
  return true;
}

}  // namespace

void load_mqtt(Section s, MqttConfig& m) {
  m.broker = s.optional_string("broker");
  m.client_id = s.optional_string("client_id");
  m.site = s.optional_string("site");
  m.area = s.optional_string("area");
  m.line = s.optional_string("line");
  m.cell = s.optional_string("cell");
  m.username = s.optional_string("username");
  m.password_file = s.optional_string("password_file");
  m.ca_file = s.optional_string("ca_file");
  m.cert_file = s.optional_string("cert_file");
  m.key_file = s.optional_string("key_file");
  if (s.has("keepalive_s")) m.keepalive_s = s.int32("keepalive_s", 5, 3600);
  if (s.has("protocol")) m.protocol = s.choice("protocol", {"3.1.1", "5"}) == 0 ? 4 : 5;
  if (s.has("outbox_max_records")) m.outbox_max_records = s.int32("outbox_max_records", 16, 1'000'000);
  s.finish();
  if (m.broker.empty()) return;  // off: nothing else is needed
  std::string why;
  if (!broker_ok(m.broker, &why)) s.fail("broker", why);
  for (const auto& [key, value] : {std::pair{"site", &m.site}, std::pair{"area", &m.area}, std::pair{"line", &m.line},
                                   std::pair{"cell", &m.cell}}) {
    if (!s.has(key)) s.fail(key, "is missing (expected the cell's ISA-95 name; broker is set)");
    if (!topic_level_ok(*value, &why)) s.fail(key, why);
  }
  if (!m.client_id.empty() && !topic_level_ok(m.client_id, &why)) s.fail("client_id", why);
  if (m.client_id.empty()) m.client_id = "ovicut-" + m.site + "-" + m.area + "-" + m.line + "-" + m.cell;
  if (!m.cert_file.empty() && m.ca_file.empty()) s.fail("cert_file", "is set without ca_file (expected both for TLS)");
  if (m.cert_file.empty() != m.key_file.empty())
    s.fail(m.cert_file.empty() ? "key_file" : "cert_file", "needs cert_file and key_file together");
  if (!m.password_file.empty() && m.username.empty())
    s.fail("password_file", "is set without username (expected both)");
}

}  // namespace ovicut::config::detail
