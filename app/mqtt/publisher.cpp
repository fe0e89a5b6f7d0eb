#include "app/mqtt/publisher.hpp"

#include <mosquitto.h>

#include <algorithm>
#include <mutex>

#include "app/mqtt/mqtt_time.hpp"
#include "app/mqtt/status_messages.hpp"

namespace ovicut::mqtt {
namespace {
using Clock = std::chrono::steady_clock;
constexpr auto kStatusEvery = std::chrono::milliseconds(100);
constexpr auto kBackoffMin = std::chrono::milliseconds(100);
constexpr auto kBackoffMax = std::chrono::milliseconds(5000);
constexpr int kLoopTimeoutMs = 10;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

void lib_init() {
  static std::once_flag once;
  std::call_once(once, [] { mosquitto_lib_init(); });
}

Publisher* self(void* obj) { return static_cast<Publisher*>(obj); }
}  // namespace

Publisher::Publisher(const config::MqttConfig& cfg, std::string password, Outbox& outbox, const Topics& topics,
                     std::string birth_info_json)
    : cfg_(cfg),
      password_(std::move(password)),
      outbox_(outbox),
      topics_(topics),
      birth_info_(std::move(birth_info_json)) {
  const auto colon = cfg_.broker.rfind(':');
  host_ = cfg_.broker.substr(0, colon);
  if (host_.size() > 2 && host_.front() == '[' && host_.back() == ']') host_ = host_.substr(1, host_.size() - 2);
  port_ = std::stoi(cfg_.broker.substr(colon + 1));
}

Publisher::~Publisher() { stop(std::chrono::milliseconds(0)); }

bool Publisher::start(const app::StatusPublisher* status, std::string* error) {
  lib_init();
  status_ = status;
  mosq_ = mosquitto_new(cfg_.client_id.c_str(), true, this);
  auto fail = [&](const std::string& what) {
    if (error) *error = "mqtt: " + what;
    if (mosq_) mosquitto_destroy(mosq_);
    mosq_ = nullptr;
    return false;
  };
  if (mosq_ == nullptr) return fail("cannot create the client");
  mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, cfg_.protocol == 5 ? MQTT_PROTOCOL_V5 : MQTT_PROTOCOL_V311);
  mosquitto_connect_callback_set(mosq_, [](mosquitto*, void* o, int rc) { self(o)->on_connect(rc); });
  mosquitto_disconnect_callback_set(mosq_, [](mosquitto*, void* o, int rc) { self(o)->on_disconnect(rc); });
  mosquitto_publish_callback_set(mosq_, [](mosquitto*, void* o, int mid) { self(o)->on_publish(mid); });
  const std::string will = R"({"online":false,"reason":"connection lost"})";
  if (mosquitto_will_set(mosq_, topics_.online.c_str(), static_cast<int>(will.size()), will.data(), 1, true) !=
      MOSQ_ERR_SUCCESS)
    return fail("cannot set the last will");
  if (!cfg_.username.empty() &&
      mosquitto_username_pw_set(mosq_, cfg_.username.c_str(), password_.empty() ? nullptr : password_.c_str()) !=
          MOSQ_ERR_SUCCESS)
    return fail("cannot set the username");
  if (!cfg_.ca_file.empty()) {
    const int rc = mosquitto_tls_set(mosq_, cfg_.ca_file.c_str(), nullptr,
                                     cfg_.cert_file.empty() ? nullptr : cfg_.cert_file.c_str(),
                                     cfg_.key_file.empty() ? nullptr : cfg_.key_file.c_str(), nullptr);
    if (rc != MOSQ_ERR_SUCCESS) return fail(std::string("TLS: ") + mosquitto_strerror(rc));
  }
  stop_.store(false);
  thread_ = std::thread([this] { loop(); });
  return true;
}

void Publisher::stop(std::chrono::milliseconds drain) {
  if (!thread_.joinable()) return;
  drain_until_ns_.store(steady_ns() + std::chrono::duration_cast<std::chrono::nanoseconds>(drain).count());
  stop_.store(true, std::memory_order_release);
  thread_.join();
  mosquitto_destroy(mosq_);
  mosq_ = nullptr;
}

PublisherStats Publisher::stats() const {
  return {connects_.load(std::memory_order_relaxed), published_.load(std::memory_order_relaxed),
          status_sent_.load(std::memory_order_relaxed)};
}

void Publisher::on_connect(int rc) {
  if (rc != 0) return;  // refused (bad credentials, ...): the loop reconnects later
  connected_.store(true, std::memory_order_release);
  connects_.fetch_add(1, std::memory_order_relaxed);
  inflight_ = false;  // sent again below, in order
  publish_retained(topics_.online, R"({"online":true})");
  publish_retained(topics_.birth, birth_info_);
  last_status_.clear();
  last_counters_key_.clear();
  poll_status(true);
}

void Publisher::on_disconnect(int) {
  connected_.store(false, std::memory_order_release);
  inflight_ = false;
}

void Publisher::on_publish(int mid) {
  if (!inflight_ || mid != inflight_mid_) return;  // a status, or a message sent again before
  outbox_.ack(inflight_seq_);
  inflight_ = false;
  published_.fetch_add(1, std::memory_order_relaxed);
}

void Publisher::publish_retained(const std::string& topic, const std::string& payload) {
  (void)mosquitto_publish(mosq_, nullptr, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 1, true);
}

void Publisher::poll_status(bool force) {
  if (status_ == nullptr) return;
  const auto now = Clock::now();
  if (!force && now - last_status_poll_ < kStatusEvery) return;
  last_status_poll_ = now;
  app::StatusSnapshot s;
  if (!status_->read(s)) return;
  nlohmann::json st = status_message(s);
  // An alarm the status listed and lists no more has been cleared: into the
  // outbox like the raised ones (the journal has no record of it).
  std::vector<std::string> active;
  for (const auto& a : st["alarms"]) active.push_back(a.get<std::string>());
  bool cleared = false;
  for (const auto& was : active_alarms_) {
    if (std::find(active.begin(), active.end(), was) != active.end()) continue;
    nlohmann::json m = {{"event", "cleared"},
                        {"code", was},
                        {"text", "cleared"},
                        {"time", iso8601_ms(wall_now_ns())},
                        {"carcass_id", s.carcass_id}};
    cleared = outbox_.append(topics_.alarms, std::move(m)) || cleared;
  }
  if (cleared) outbox_.sync();
  active_alarms_ = std::move(active);
  if (!connected()) return;
  std::string body = st.dump();
  if (body != last_status_) {
    last_status_ = body;
    st["time"] = iso8601_ms(wall_now_ns());
    publish_retained(topics_.status, st.dump());
    status_sent_.fetch_add(1, std::memory_order_relaxed);
  }
  nlohmann::json c = counters_message(s);
  nlohmann::json key = c;
  key.erase("carcasses_per_hour");  // moves with the clock: not a change of its own
  if (std::string k = key.dump(); k != last_counters_key_) {
    last_counters_key_ = k;
    c["time"] = iso8601_ms(wall_now_ns());
    publish_retained(topics_.counters, c.dump());
  }
}

void Publisher::send_outbox() {
  if (!connected() || inflight_) return;
  OutboxEntry e;
  if (!outbox_.front(e)) return;
  int mid = 0;
  const int rc =
      mosquitto_publish(mosq_, &mid, e.topic.c_str(), static_cast<int>(e.payload.size()), e.payload.data(), 1, false);
  if (rc != MOSQ_ERR_SUCCESS) return;
  inflight_ = true;
  inflight_mid_ = mid;
  inflight_seq_ = e.seq;
}

void Publisher::loop() {
  auto backoff = kBackoffMin;
  auto next_try = Clock::now();
  bool first = true;
  for (;;) {
    if (stop_.load(std::memory_order_acquire)) {
      // Orderly stop: what is in the outbox goes out, if the broker is (or
      // comes) back within the drain time; what is left waits on disk.
      const bool drained = outbox_.pending() == 0 && !inflight_;
      if (drained || steady_ns() >= drain_until_ns_.load()) break;
    }
    if (!tcp_up_ && Clock::now() >= next_try) {
      const int rc = first ? mosquitto_connect_async(mosq_, host_.c_str(), port_, cfg_.keepalive_s)
                           : mosquitto_reconnect_async(mosq_);
      first = rc != MOSQ_ERR_SUCCESS && first;
      tcp_up_ = rc == MOSQ_ERR_SUCCESS;
      if (!tcp_up_) {
        next_try = Clock::now() + backoff;
        backoff = std::min(backoff * 2, kBackoffMax);
      }
    }
    if (tcp_up_) {
      const int rc = mosquitto_loop(mosq_, kLoopTimeoutMs, 1);
      if (rc != MOSQ_ERR_SUCCESS) {
        tcp_up_ = false;
        connected_.store(false, std::memory_order_release);
        inflight_ = false;
        next_try = Clock::now() + backoff;
        backoff = std::min(backoff * 2, kBackoffMax);
      } else if (connected()) {
        backoff = kBackoffMin;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(kLoopTimeoutMs));
    }
    poll_status(false);
    send_outbox();
  }
  if (connected()) {
    poll_status(true);
    const std::string off = R"({"online":false,"reason":"stopped"})";
    publish_retained(topics_.online, off);
    mosquitto_disconnect(mosq_);
    for (int i = 0; i < 20 && mosquitto_loop(mosq_, kLoopTimeoutMs, 1) == MOSQ_ERR_SUCCESS; ++i) {
    }
  }
  connected_.store(false, std::memory_order_release);
}

}  // namespace ovicut::mqtt
