#pragma once
// HmiServer: the operator's web page and its API (docs/hmi.md), served by
// civetweb on its own threads. It reads the status snapshots the cycle
// publishes (StatusPublisher, the same ones the status file is written from)
// and sends commands through the control socket exactly as `ovicut ctl` does,
// tagged `from hmi ADDRESS:PORT` so the cycle journals who sent them. The
// control cycle never waits for it and never sees it.
//
// Bounds: `threads` workers (each request or live stream holds one),
// at most `max_streams` live streams (/api/events) so requests always find a
// worker, request headers of at most 8 KiB read within `request_timeout_ms`,
// command bodies of at most 512 bytes; connections beyond the workers wait in
// a bounded queue.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "app/status/status_publisher.hpp"
#include "app/hmi/alarm_board.hpp"
#include "app/hmi/token_gate.hpp"
#include "config/cell_config.hpp"

struct mg_context;
struct mg_connection;

namespace ovicut::hmi {

struct HmiOptions {
  std::string listen = "127.0.0.1:8080";  // IPv4 HOST:PORT (port 0: any free port, for tests)
  std::string token;                      // "" : read-only (no command accepted)
  std::string control_socket;             // where commands go (ControlServer)
  std::string plan_dir;                   // carcass-N.plan.svg
  std::string calibration_file;           // calib.json in use
  config::CalibrationConfig calibration;  // its validity limits
  int threads = 16;
  int max_streams = 8;
  int request_timeout_ms = 2000;
  int status_period_ms = 100;  // how often the watcher reads the snapshot
};

class HmiServer {
 public:
  HmiServer(HmiOptions o, const app::StatusPublisher& status);
  ~HmiServer();
  HmiServer(const HmiServer&) = delete;
  HmiServer& operator=(const HmiServer&) = delete;

  // Binds and starts the threads. False with "HOST:PORT: what" in *error.
  bool start(std::string* error);
  // Ends the live streams, joins every thread. Idempotent.
  void stop();
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::string url() const;

  // civetweb's entry (public for the C callback).
  int handle(mg_connection* c);

 private:
  void watch();
  int serve_events(mg_connection* c);
  int serve_command(mg_connection* c);
  int serve_calibration(mg_connection* c);
  int serve_plan(mg_connection* c);
  int serve_status(mg_connection* c);
  std::string latest_view(std::uint64_t* version);

  HmiOptions o_;
  const app::StatusPublisher& status_;
  TokenGate gate_;
  AlarmBoard board_;
  mg_context* ctx_ = nullptr;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> streams_{0};
  std::thread watcher_;
  std::mutex view_mu_;
  std::condition_variable view_cv_;
  std::string view_;  // the latest view JSON
  std::uint64_t view_version_ = 0;
};

}  // namespace ovicut::hmi
