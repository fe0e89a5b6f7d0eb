#pragma once
// ControlServer: the operator / HMI command channel (`ovicut ctl`,
// docs/services.md). A UNIX stream socket, mode 0660 (owner and group), served
// by its own thread; the control cycle sees commands through a lock-free queue
// and answers each one.
//
// Protocol: one connection = one request line (at most 127 bytes, '\n'
// terminated; EOF also ends it) and one answer line, then the server closes:
//   Reset|Start|Stop|Hold|Unhold|Suspend|Unsuspend|Abort|Clear (any case)
//       -> "ok TEXT" | "refused TEXT"   the cycle's verdict (reply())
//       -> "pending TEXT"               no verdict within the reply timeout (1 s);
//                                       the command stays queued for the cycle
//       -> "busy TEXT"                  the command queue (or client table) is full
//   status -> the latest StatusSnapshot as the status file's JSON, one line
//   anything else -> "error unknown command ..." (nothing reaches the cycle)
// A client that connects and says nothing is dropped after the idle timeout
// (5 s) and never holds up the others (all I/O is non-blocking, polled).
//
// Threads: start()/stop() at start-up / shut-down (may block, allocate, fail).
// poll() and reply() are for the control cycle only (one thread): no
// allocation, no lock, no system call. Bounded: 8 clients at a time, 64
// queued commands, 64 queued replies; a reply for a request whose client has
// gone (pending, timed out) is dropped.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "app/control/control_request.hpp"
#include "app/support/spsc_ring.hpp"
#include "app/status/status_publisher.hpp"

namespace ovicut::app {

class ControlServer {
 public:
  // status: where `status` requests read from (may be null: they are refused).
  explicit ControlServer(std::string socket_path, const StatusPublisher* status = nullptr);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Before start(): how long a client waits for the cycle's verdict, and how
  // long a silent client is kept.
  void set_timeouts(std::chrono::milliseconds reply, std::chrono::milliseconds idle);

  // Binds the socket and starts the thread. A stale socket (nobody answers) is
  // removed first; a live one (another controller) or a path that is not a
  // socket is refused. False with "PATH: what" in *error.
  bool start(std::string* error);
  // Prompt (the thread is woken through an eventfd): closes every client,
  // joins, removes the socket. Idempotent.
  void stop();

  // Cycle side.
  bool poll(ControlRequest& out);
  // text: NUL-terminated, truncated to 95 bytes; may be null.
  void reply(std::uint32_t request_id, bool accepted, const char* text);

  [[nodiscard]] const std::string& socket_path() const { return path_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t dropped_replies() const { return dropped_replies_.load(std::memory_order_relaxed); }
  // Clients connected now (accepted, not yet answered or dropped).
  [[nodiscard]] int connected_clients() const { return connected_.load(std::memory_order_relaxed); }

  struct Reply {
    std::uint32_t id = 0;
    bool accepted = false;
    char text[96] = {};
  };

 private:
  static constexpr int kMaxClients = 8;
  static constexpr std::size_t kLineMax = 128;
  struct Client {
    int fd = -1;
    char buf[kLineMax] = {};
    std::size_t len = 0;
    bool counted = false;   // in connected_ (not the busy answer's stand-in)
    bool awaiting = false;  // the line was queued; waiting for reply()
    std::uint32_t id = 0;
    ControlCommand command = ControlCommand::Stop;
    std::int64_t deadline_ms = 0;  // idle or reply deadline, monotonic ms
  };
  void loop();
  void accept_clients(std::int64_t now_ms);
  void read_client(Client& c, std::int64_t now_ms);
  void handle_line(Client& c, std::int64_t now_ms);
  void answer(Client& c, const char* verdict, const char* text);
  void drop(Client& c);

  std::string path_;
  const StatusPublisher* status_;
  std::chrono::milliseconds reply_timeout_{1000};
  std::chrono::milliseconds idle_timeout_{5000};
  SpscRing<ControlRequest> requests_q_{64};
  SpscRing<Reply> replies_q_{64};
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  std::thread thread_;
  Client clients_[kMaxClients];
  std::unique_ptr<char[]> json_;  // the `status` answer
  std::uint32_t next_id_ = 1;
  std::atomic<std::uint64_t> requests_{0};
  std::atomic<std::uint64_t> dropped_replies_{0};
  std::atomic<std::uint64_t> reply_overflow_{0};
  std::atomic<int> connected_{0};
};

}  // namespace ovicut::app
