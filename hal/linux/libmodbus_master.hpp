#pragma once
// LibmodbusMaster: hal::ModbusMaster over libmodbus 3.1 (Modbus TCP or RTU).
//
// Contract (in addition to hal/modbus_master.hpp)
// - Owns one libmodbus context, created in the constructor (the only
//   allocation; a host name that is not a numeric IPv4 address is resolved by
//   getaddrinfo on each connection attempt, which allocates: reconnection is
//   not the steady state). The context belongs to the thread that makes the
//   requests; never share one master between threads.
// - libmodbus error recovery is NONE (its LINK mode sleeps and loops forever);
//   reconnection is this class's state machine, timed by the injected clock:
//   Disconnected -> Connecting -> Connected; any failure -> Backoff, next
//   attempt after `delay`, delay = reconnect_min, doubling per consecutive
//   failure, capped at reconnect_max; reset by a successful request.
// - TCP: a Timeout or a malformed answer closes the socket (a late answer
//   would otherwise be taken for the next request's). RTU: the line is
//   flushed and kept open; only an Io error closes the port.
// - A request blocks at most about twice the response timeout (libmodbus waits
//   response_timeout for the first bytes, then byte_timeout, set equal, for the
//   rest), plus one connect (bounded by the same timeout for TCP).
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hal/clock.hpp"
#include "hal/modbus_master.hpp"

struct _modbus;  // libmodbus's opaque context

namespace ovicut::hal {

struct LibmodbusOptions {
  enum class Transport { Tcp, Rtu } transport = Transport::Tcp;
  std::string host = "127.0.0.1";            // TCP: IPv4/IPv6 address or host name
  int port = 502;                            // TCP
  std::string serial_device = "/dev/ttyS0";  // RTU
  int baud = 115200;
  char parity = 'N';  // N, E, O
  int data_bits = 8, stop_bits = 1;
  int unit_id = 1;
  Nanos response_timeout = ms_to_ns(50);
  Nanos reconnect_min = ms_to_ns(100);
  Nanos reconnect_max = ms_to_ns(2000);
};

class LibmodbusMaster final : public ModbusMaster {
 public:
  // Throws std::invalid_argument for bad options and std::runtime_error when
  // libmodbus refuses to create the context (start-up only). Does not connect.
  LibmodbusMaster(const LibmodbusOptions& options, const Clock& clock);
  ~LibmodbusMaster() override;
  LibmodbusMaster(const LibmodbusMaster&) = delete;
  LibmodbusMaster& operator=(const LibmodbusMaster&) = delete;

  ModbusStatus read_coils(std::uint16_t address, std::span<std::uint8_t> dest) override;
  ModbusStatus read_discrete_inputs(std::uint16_t address, std::span<std::uint8_t> dest) override;
  ModbusStatus read_input_registers(std::uint16_t address, std::span<std::uint16_t> dest) override;
  ModbusStatus read_holding_registers(std::uint16_t address, std::span<std::uint16_t> dest) override;
  ModbusStatus write_coils(std::uint16_t address, std::span<const std::uint8_t> src) override;
  ModbusStatus write_register(std::uint16_t address, std::uint16_t value) override;
  ModbusStatus write_registers(std::uint16_t address, std::span<const std::uint16_t> src) override;
  void set_response_timeout(Nanos timeout) override;
  [[nodiscard]] ModbusConnectionState state() const override { return state_.load(std::memory_order_acquire); }
  void close() override;

  // Takes an already connected stream socket (TCP transport) as the link:
  // state Connected, the master closes it on the next failure or close().
  // For tests and the response fuzzer (tests/fuzz), which answer from the
  // other end of a socketpair; the cell always connects by host and port.
  void adopt_socket(int fd);

  // Diagnostics (owner thread).
  [[nodiscard]] Nanos backoff_delay() const { return delay_; }        // the delay the next failure will use
  [[nodiscard]] Nanos next_attempt() const { return next_attempt_; }  // valid in Backoff
  [[nodiscard]] std::uint32_t connect_attempts() const { return attempts_; }
  [[nodiscard]] std::uint32_t connects() const { return connects_; }

 private:
  ModbusStatus ensure_link();
  ModbusStatus fail(int err);
  void enter_backoff();
  template <typename F>
  ModbusStatus request(F&& f);

  LibmodbusOptions opt_;
  const Clock& clock_;
  _modbus* ctx_ = nullptr;
  bool stream_ = true;  // TCP
  std::atomic<ModbusConnectionState> state_{ModbusConnectionState::Disconnected};
  Nanos delay_;
  Nanos next_attempt_ = 0;
  std::uint32_t attempts_ = 0, connects_ = 0;
};

}  // namespace ovicut::hal
