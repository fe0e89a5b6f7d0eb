#pragma once
// MqttSession: what `ovicut run` and `ovicut sim` add for [mqtt] (docs/mqtt.md):
// the outbox beside the journal, the tap on the journal's writer thread and
// the publisher's thread. Start-up order: create() (before the journal is
// opened) -> journal.set_tap(&tap()) -> journal.open() -> start(status);
// shut-down: journal.close() (the last records reach the outbox) -> stop().
#include <chrono>
#include <memory>
#include <string>

#include "app/journal/journal.hpp"
#include "app/mqtt/outbox.hpp"
#include "app/mqtt/publisher.hpp"
#include "app/mqtt/record_tap.hpp"
#include "app/mqtt/topics.hpp"
#include "app/status/status_publisher.hpp"
#include "config/cell_config.hpp"

namespace ovicut::mqtt {

// The outbox of a journal: "<journal>.mqtt-outbox".
std::string outbox_path(const std::string& journal_path);

class MqttSession {
 public:
  // Null when [mqtt] has no broker. Throws config::ConfigError for an
  // unreadable password file, std::runtime_error when the outbox cannot be
  // opened (start-up only). calibration_date: calib.json's date, or "".
  static std::unique_ptr<MqttSession> create(const config::CellConfig& cfg, const std::string& journal_path,
                                             std::string calibration_date);
  ~MqttSession();

  app::JournalTap& tap() { return tap_; }
  // Starts the publisher; false with the reason in *error.
  bool start(const app::StatusPublisher* status, std::string* error);
  void stop(std::chrono::milliseconds drain = std::chrono::milliseconds(5000));

  Outbox& outbox() { return outbox_; }
  Publisher& publisher() { return publisher_; }
  [[nodiscard]] const Topics& topics() const { return topics_; }

 private:
  MqttSession(const config::CellConfig& cfg, const std::string& journal_path, std::string calibration_date,
              std::string password);
  Topics topics_;
  Outbox outbox_;
  RecordTap tap_;
  Publisher publisher_;
};

}  // namespace ovicut::mqtt
