#pragma once
// ValveTerminalServer: the valve-terminal simulator as a real Modbus TCP
// server (libmodbus, modbus_reply on a modbus_mapping_t that points at the
// model's tables), listening on 127.0.0.1 only - never on every interface.
//
// - start(): binds 127.0.0.1:port (port 0: the kernel picks a free one, and
//   start() returns it), then serves from its own thread: poll() over the
//   listening socket and up to kMaxClients connections, stepping the model by
//   the monotonic clock at least every 2 ms. Returns errno on failure (e.g.
//   EADDRINUSE).
// - stop(): wakes the thread (eventfd), joins it, closes every socket.
//   Bounded: returns within one poll turn plus one reply (about 100 ms worst case).
// - connection_drop (while active): closes every client socket and every new
//   connection as soon as it is accepted. drop_connections(): once.
// - slow_responses (while active): each reply is held back for
//   VtServerOptions::slow_response (default 200 ms > the 50 ms master timeout).
// - with_model(f): runs f(model) under the server's lock, for fault injection
//   and test hooks; model time is the server's monotonic clock (now()).
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include "algo/base/expected.hpp"
#include "config/cell_config.hpp"
#include "hal/clock.hpp"
#include "sim/valve_terminal/valve_terminal_model.hpp"
#include "sim/net/loopback_listener.hpp"

struct _modbus;
struct _modbus_mapping_t;

namespace ovicut::sim {

struct VtServerOptions {
  std::uint16_t port = 0;
  hal::Nanos slow_response = hal::ms_to_ns(200);
  // Simulated time: the owner steps the model (with_model(m.step(now)));
  // the server thread only serves the tables.
  bool external_time = false;
};

class ValveTerminalServer {
 public:
  static constexpr std::size_t kMaxClients = 8;

  explicit ValveTerminalServer(const config::ModbusMap& map, const VtServerOptions& opt = {},
                               const VtModelParams& params = {});
  ~ValveTerminalServer();
  ValveTerminalServer(const ValveTerminalServer&) = delete;
  ValveTerminalServer& operator=(const ValveTerminalServer&) = delete;

  Expected<std::uint16_t, int> start();
  void stop();
  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] bool running() const { return thread_.joinable(); }
  [[nodiscard]] hal::Nanos now() const { return clock_.now(); }

  template <typename F>
  auto with_model(F&& f) {
    std::lock_guard<std::mutex> lock(mu_);
    return f(model_);
  }
  void drop_connections() { drop_once_.store(true); }

  [[nodiscard]] std::size_t clients() const { return clients_n_.load(); }
  [[nodiscard]] std::uint64_t requests() const { return requests_.load(); }
  [[nodiscard]] std::uint64_t accepted() const { return accepted_.load(); }

 private:
  struct Client {
    int fd = -1;
    bool pending = false;
    int len = 0;
    hal::Nanos due = 0;
    std::array<std::uint8_t, 260> query{};  // MODBUS_TCP_MAX_ADU_LENGTH
  };
  void run();
  void close_client(Client& c);
  void serve(Client& c);
  void reply(Client& c);

  hal::SystemClock clock_;
  VtServerOptions opt_;
  std::mutex mu_;
  ValveTerminalModel model_;
  _modbus* ctx_ = nullptr;
  _modbus_mapping_t* mapping_ = nullptr;
  LoopbackListener listener_;
  std::uint16_t port_ = 0;
  std::array<Client, kMaxClients> clients_{};
  std::atomic<bool> stop_{false}, drop_once_{false};
  std::atomic<std::size_t> clients_n_{0};
  std::atomic<std::uint64_t> requests_{0}, accepted_{0};
  std::thread thread_;
};

}  // namespace ovicut::sim
