#pragma once
// ScannerLink: the scanner driver of hal::Scanner over the scanner link
// (docs/scanner-link.md), TCP (hal/linux/tcp_stream.hpp) to the scanner
// bridge, the small vendor-SDK program on the scanner PC. ovicut is the
// client; requests are `SCAN <seq>\n` and `TARGET <seq>\n`, replies a 16-byte
// header (OVSC, seq, kind, length) and a payload (scanner_wire.hpp).
//
// Lifecycle (drivers/driver_error.hpp): the constructor stores the options
// and the injected clock, no I/O; configure() checks the timings, opens the
// stream's wake fd and starts the one I/O thread (joined by the destructor).
// The cycle's side is hal::Scanner: trigger()/trigger_target() store the job
// and wake the thread, poll() reads an atomic (the scanner's step). Neither
// blocks nor allocates; the calling thread never touches the socket. Before
// configure() succeeds a trigger answers false.
//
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

#include "algo/base/expected.hpp"
#include "config/cell_config.hpp"
#include "drivers/driver_error.hpp"
#include "hal/clock.hpp"
#include "hal/linux/tcp_stream.hpp"
#include "hal/scanner.hpp"

namespace ovicut::drivers {

struct ScannerLinkOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 47300;
  hal::Nanos timeout = hal::ms_to_ns(3000);  // trigger to complete reply ([scanner] trigger_timeout_ms)
  hal::Nanos reconnect_min = hal::ms_to_ns(100);
  hal::Nanos reconnect_max = hal::ms_to_ns(2000);

  // From [scanner] (host, port, trigger_timeout_ms).
  static ScannerLinkOptions from_config(const config::ScannerConfig& cfg);
};

// Why the last job failed (diagnostics; valid once poll() says Failed).
enum class ScanError : std::uint8_t { None, Timeout, Disconnected, Protocol, Capacity, Bridge, BadPose };
const char* to_string(ScanError e);

class ScannerLink : public hal::Scanner {
 public:
  static constexpr std::size_t kMaxErrorText = 255;

  ScannerLink(const ScannerLinkOptions& options, const hal::Clock& clock);
  ~ScannerLink() override;
  ScannerLink(const ScannerLink&) = delete;
  ScannerLink& operator=(const ScannerLink&) = delete;

  // Start-up, once: the timings, the wake fd, the I/O thread.
  Expected<void, DriverError> configure();

  bool trigger(cloud::PointCloud& out) override;
  bool trigger_target() override;
  hal::ScanState poll() override { return state_.load(std::memory_order_acquire); }
  [[nodiscard]] Pose target() const override { return target_; }
  void acknowledge() override;

  // Diagnostics, any thread.
  [[nodiscard]] ScanError last_error() const { return error_.load(std::memory_order_acquire); }
  // The bridge's text of the last error reply (valid while Failed with Bridge).
  [[nodiscard]] const char* bridge_error() const { return error_text_.data(); }
  // The bridge's own text for an error reply, else what went wrong on the link.
  [[nodiscard]] const char* failure_reason() const override {
    return last_error() == ScanError::Bridge ? bridge_error() : to_string(last_error());
  }
  [[nodiscard]] bool connected() const { return connected_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint32_t connects() const { return connects_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint32_t resets() const { return resets_.load(std::memory_order_relaxed); }

 private:
  enum class Job : std::uint8_t { Scan, Target };

  bool start_job(Job job, cloud::PointCloud* out);
  void run();
  void do_job(hal::Nanos deadline);
  void finish(ScanError e);
  void try_connect(hal::Nanos deadline);
  void reset_connection();
  void enter_backoff();

  ScannerLinkOptions opt_;
  const hal::Clock& clock_;
  hal::TcpStream stream_;
  hal::Nanos delay_;
  hal::Nanos next_attempt_ = 0;

  // The job: written by the caller while Idle, read by the thread after job_.
  cloud::PointCloud* out_ = nullptr;
  Job kind_ = Job::Scan;
  std::uint32_t seq_ = 0;
  Pose target_;
  std::array<char, kMaxErrorText + 1> error_text_{};

  std::atomic<hal::ScanState> state_{hal::ScanState::Idle};
  std::atomic<ScanError> error_{ScanError::None};
  std::atomic<bool> job_{false}, connected_{false};
  std::atomic<std::uint32_t> connects_{0}, resets_{0};
  std::thread thread_;
};

}  // namespace ovicut::drivers
