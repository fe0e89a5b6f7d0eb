#include "app/mqtt/mqtt_session.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "app/mqtt/mqtt_time.hpp"
#include "config/loader.hpp"

namespace ovicut::mqtt {
namespace {

// One line, private to its owner (a password others can read is no secret).
std::string read_password(const std::string& path) {
  auto fail = [&](const std::string& what) -> std::string {
    throw config::ConfigError(path + ": mqtt.password_file: " + what);
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(std::string("cannot be read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail("is not a regular file");
  if ((st.st_mode & 077) != 0) fail("lets group or others read it (expected mode 0600 or 0400)");
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) fail("cannot be read");
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
  if (line.empty()) fail("is empty (expected one line, the password)");
  return line;
}

std::string birth_info(const config::CellConfig& cfg, const std::string& outbox) {
  nlohmann::json b = {{"client_id", cfg.mqtt.client_id},
                      {"cell_name", cfg.name},
                      {"software", "ovicut"},
                      {"protocol", cfg.mqtt.protocol == 5 ? "5" : "3.1.1"},
                      {"started", iso8601_ms(wall_now_ns())},
                      {"outbox", outbox},
                      {"commands", "none (read-only publisher)"}};
  return b.dump();
}

}  // namespace

std::string outbox_path(const std::string& journal_path) { return journal_path + ".mqtt-outbox"; }

MqttSession::MqttSession(const config::CellConfig& cfg, const std::string& journal_path, std::string calibration_date,
                         std::string password)
    : topics_(Topics::of(cfg.mqtt)),
      outbox_(outbox_path(journal_path), static_cast<std::size_t>(cfg.mqtt.outbox_max_records), topics_.alarms),
      tap_(outbox_, topics_, std::move(calibration_date)),
      publisher_(cfg.mqtt, std::move(password), outbox_, topics_, birth_info(cfg, outbox_path(journal_path))) {}

MqttSession::~MqttSession() {
  stop(std::chrono::milliseconds(0));
  outbox_.close();
}

std::unique_ptr<MqttSession> MqttSession::create(const config::CellConfig& cfg, const std::string& journal_path,
                                                 std::string calibration_date) {
  if (cfg.mqtt.broker.empty()) return nullptr;
  std::string password = cfg.mqtt.password_file.empty() ? std::string() : read_password(cfg.mqtt.password_file);
  std::unique_ptr<MqttSession> s(new MqttSession(cfg, journal_path, std::move(calibration_date), std::move(password)));
  std::string err;
  if (!s->outbox_.open(&err)) throw std::runtime_error(err);
  return s;
}

bool MqttSession::start(const app::StatusPublisher* status, std::string* error) {
  return publisher_.start(status, error);
}

void MqttSession::stop(std::chrono::milliseconds drain) { publisher_.stop(drain); }

}  // namespace ovicut::mqtt
