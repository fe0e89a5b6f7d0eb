#pragma once
// TcpScanner: hal::Scanner over the scanner link (docs/scanner-link.md): TCP
// to the scanner bridge, the small vendor-SDK program on the scanner PC.
// ovicut is the client; requests are `SCAN <seq>\n` and `TARGET <seq>\n`,
// replies a 16-byte header (OVSC, seq, kind, length) and a payload.
//
// Contract (in addition to hal/scanner.hpp)
// - One I/O thread, started by the constructor (which throws
//   std::runtime_error at start-up when it cannot make its eventfd), joined by
//   the destructor. trigger()/trigger_target() store the job and wake the
//   thread with one eventfd write; poll() reads an atomic. Neither blocks nor
//   allocates; the calling thread never touches the socket.
// - The thread writes the cloud straight into the caller's buffer, up to its
//   capacity; the rest of a larger delivery is read and discarded (the stream
//   stays in step) and the scan is Failed (Capacity).
// - A scan not complete within `timeout` of the trigger is Failed (Timeout)
//   and the connection is reset: a late reply would be taken for the next one.
// - Wrong magic, wrong seq, wrong kind, a cloud length not a multiple of 12,
//   a target length other than 128, or bytes from the bridge while no request
//   is out: Failed (Protocol), connection reset.
// - An error reply (kind 3): Failed (Bridge), its text in bridge_error(); the
//   connection is kept.
// - Reconnection: the thread connects in the background and after every
//   reset; after a failed attempt or a reset the next attempt waits `delay`,
//   delay = reconnect_min doubling per consecutive failure up to
//   reconnect_max, back to reconnect_min after a good reply. A trigger while
//   disconnected waits for the connection within its timeout.
// - The host is resolved by getaddrinfo on the I/O thread at each attempt.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

#include "hal/clock.hpp"
#include "hal/scanner.hpp"

namespace ovicut::hal {

struct TcpScannerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 47300;
  Nanos timeout = ms_to_ns(3000);  // trigger to complete reply ([scanner] trigger_timeout_ms)
  Nanos reconnect_min = ms_to_ns(100);
  Nanos reconnect_max = ms_to_ns(2000);
};

// Why the last job failed (diagnostics; valid once poll() says Failed).
enum class ScanError : std::uint8_t { None, Timeout, Disconnected, Protocol, Capacity, Bridge, BadPose };
const char* to_string(ScanError e);

class TcpScanner final : public Scanner {
 public:
  static constexpr std::size_t kMaxErrorText = 255;

  explicit TcpScanner(const TcpScannerOptions& options);
  ~TcpScanner() override;
  TcpScanner(const TcpScanner&) = delete;
  TcpScanner& operator=(const TcpScanner&) = delete;

  bool trigger(cloud::PointCloud& out) override;
  bool trigger_target() override;
  ScanState poll() override { return state_.load(std::memory_order_acquire); }
  [[nodiscard]] Pose target() const override { return target_; }
  void acknowledge() override;

  // Diagnostics, any thread.
  [[nodiscard]] ScanError last_error() const { return error_.load(std::memory_order_acquire); }
  // The bridge's text of the last error reply (valid while Failed with Bridge).
  [[nodiscard]] const char* bridge_error() const { return error_text_.data(); }
  [[nodiscard]] bool connected() const { return connected_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint32_t connects() const { return connects_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint32_t resets() const { return resets_.load(std::memory_order_relaxed); }

 private:
  enum class Io : std::uint8_t { Ok, Timeout, Closed, Quit };
  enum class Job : std::uint8_t { Scan, Target };

  bool start_job(Job job, cloud::PointCloud* out);
  void run();
  void do_job(Nanos deadline);
  void finish(ScanError e);
  void try_connect(Nanos deadline);
  void reset_connection();
  void enter_backoff();
  bool wait_until(Nanos t);  // false on quit
  Io read_exact(void* buf, std::size_t n, Nanos deadline);
  Io write_all(const void* buf, std::size_t n, Nanos deadline);
  Io discard(std::size_t n, Nanos deadline);
  Io wait_fd(short events, Nanos deadline);
  void drain_wake() const;

  TcpScannerOptions opt_;
  SystemClock clock_;
  int wake_fd_ = -1;
  int fd_ = -1;  // I/O thread only
  Nanos delay_;
  Nanos next_attempt_ = 0;

  // The job: written by the caller while Idle, read by the thread after job_.
  cloud::PointCloud* out_ = nullptr;
  Job kind_ = Job::Scan;
  std::uint32_t seq_ = 0;
  Pose target_;
  std::array<char, kMaxErrorText + 1> error_text_{};
  std::array<char, 4096> scratch_{};  // discarded payload (I/O thread)

  std::atomic<ScanState> state_{ScanState::Idle};
  std::atomic<ScanError> error_{ScanError::None};
  std::atomic<bool> job_{false}, quit_{false}, connected_{false};
  std::atomic<std::uint32_t> connects_{0}, resets_{0};
  std::thread thread_;
};

}  // namespace ovicut::hal
