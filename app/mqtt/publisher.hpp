#pragma once
// Publisher: the cell's MQTT client on a thread of its own (libmosquitto,
// MQTT 3.1.1 or 5; docs/mqtt.md). Nothing here is called by the control
// cycle: it reads the status through the StatusPublisher's seqlock and the
// alarms and cycle records from the outbox the journal's writer fills.
//
// - Connects without blocking (mosquitto_connect_async) and reconnects with
//   a back-off of 0.1 s doubling to 5 s; a broker that accepts the TCP
//   connection and never answers is dropped after the keepalive.
// - On every connection: `online` {"online":true} and `birth` (retained),
//   the last will `online` {"online":false} (retained), then the status and
//   the counters again.
// - status/counters: retained, QoS 1, on change, at most every 100 ms.
// - The outbox: QoS 1, one message in flight at a time, in sequence order;
//   acknowledged in the outbox on PUBACK. After a reconnection the message
//   in flight is sent again (a duplicate with the same seq can arrive).
// - Read-only: it subscribes to nothing.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "app/mqtt/outbox.hpp"
#include "app/mqtt/topics.hpp"
#include "app/status/status_publisher.hpp"
#include "config/cell_config.hpp"

struct mosquitto;

namespace ovicut::mqtt {

struct PublisherStats {
  std::uint64_t connects = 0;     // CONNACKs accepted
  std::uint64_t published = 0;    // outbox messages PUBACKed
  std::uint64_t status_sent = 0;  // status messages sent
};

class Publisher {
 public:
  // password: the password file's line ("" : none). status may be null.
  Publisher(const config::MqttConfig& cfg, std::string password, Outbox& outbox, const Topics& topics,
            std::string birth_info_json);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Creates the client and starts the thread. False with the reason in *error.
  bool start(const app::StatusPublisher* status, std::string* error);
  // Sends what the outbox holds for up to `drain` (connecting if need be), says
  // "offline" (retained), disconnects and joins the thread. Idempotent.
  void stop(std::chrono::milliseconds drain);

  [[nodiscard]] bool connected() const { return connected_.load(std::memory_order_acquire); }
  [[nodiscard]] PublisherStats stats() const;

  // libmosquitto's callbacks (on the publisher's thread).
  void on_connect(int rc);
  void on_disconnect(int rc);
  void on_publish(int mid);

 private:
  void loop();
  void poll_status(bool force);
  void send_outbox();
  void publish_retained(const std::string& topic, const std::string& payload);

  config::MqttConfig cfg_;
  std::string password_;
  Outbox& outbox_;
  const Topics& topics_;
  std::string birth_info_;
  std::string host_;
  int port_ = 0;
  const app::StatusPublisher* status_ = nullptr;
  mosquitto* mosq_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> drain_until_ns_{0};
  std::atomic<bool> connected_{false};
  bool tcp_up_ = false;
  bool inflight_ = false;
  int inflight_mid_ = 0;
  std::uint64_t inflight_seq_ = 0;
  std::string last_status_, last_counters_key_;
  std::vector<std::string> active_alarms_;  // as the last status read listed them
  std::chrono::steady_clock::time_point last_status_poll_{};
  std::atomic<std::uint64_t> connects_{0}, published_{0}, status_sent_{0};
};

}  // namespace ovicut::mqtt
