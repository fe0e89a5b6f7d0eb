#pragma once
// ModbusMaster: the client side of a Modbus link (TCP or RTU) to one slave,
// the valve terminal. The four data tables of the Modbus model, read and
// written by zero-based PDU address (the address on the wire, not the 1-based
// "reference" of some tools).
//
// Contract
// - Blocking. Every request waits at most the response timeout
//   (set_response_timeout) for its answer, plus the time of one connection
//   attempt when the master is due to reconnect. It therefore NEVER runs on
//   the control cycle's thread: the valve-terminal driver calls it from its own
//   I/O thread (drivers/valve_terminal) or in lockstep with simulated time.
// - Not thread-safe: one master (one libmodbus context) belongs to one thread.
//   Only state() may be read from any thread.
// - Memory: the caller owns every buffer; a span's size is the number of
//   items (bits as one byte each, 0 or 1; registers as uint16). A request
//   allocates nothing after construction.
// - Sizes: 1..2000 bits or 1..125 registers per read, 1..1968 coils or
//   1..123 registers per write (the Modbus PDU limits); outside them the call
//   fails with InvalidArgument without touching the bus.
// - Connection: the master owns its reconnection (error recovery of the
//   library is off). A request made while Disconnected starts a connection
//   attempt first; one made during Backoff fails at once with Disconnected
//   (no I/O) until the back-off delay has run out. A failed attempt, an Io
//   error or a Timeout on a stream transport closes the link and enters
//   Backoff; the delay starts at the configured minimum and doubles on each
//   consecutive failed attempt up to the maximum; a successful request resets it.
//   A Modbus exception leaves the link up (the slave answered).
//
// Failure modes (ModbusError::kind)
//   Timeout          no complete answer within the response timeout
//   Disconnected     no link: refused, reset or closed by the peer (also
//                    mid-request), or waiting out a back-off
//   Exception        the slave answered with a Modbus exception (code)
//   Io               any other I/O error, or a malformed answer (bad CRC,
//                    wrong transaction id, wrong length)
//   InvalidArgument  a size outside the PDU limits; no request was sent
#include <cstdint>
#include <span>

#include "algo/base/expected.hpp"
#include "hal/clock.hpp"

namespace ovicut::hal {

enum class ModbusErrorKind : std::uint8_t { Timeout, Disconnected, Exception, Io, InvalidArgument };

// Standard exception codes (Modbus Application Protocol v1.1b, section 7).
enum class ModbusExceptionCode : std::uint8_t {
  None = 0,
  IllegalFunction = 1,
  IllegalDataAddress = 2,
  IllegalDataValue = 3,
  SlaveDeviceFailure = 4,
  Acknowledge = 5,
  SlaveDeviceBusy = 6,
  MemoryParity = 8,
  GatewayPathUnavailable = 10,
  GatewayTargetFailed = 11,
};

struct ModbusError {
  ModbusErrorKind kind = ModbusErrorKind::Io;
  ModbusExceptionCode exception = ModbusExceptionCode::None;  // set for kind == Exception
  int sys_errno = 0;  // the OS or library error number behind Io/Timeout/Disconnected, 0 if none

  static ModbusError timeout() { return {ModbusErrorKind::Timeout, ModbusExceptionCode::None, 0}; }
  static ModbusError disconnected(int e = 0) { return {ModbusErrorKind::Disconnected, ModbusExceptionCode::None, e}; }
  static ModbusError io(int e = 0) { return {ModbusErrorKind::Io, ModbusExceptionCode::None, e}; }
  static ModbusError exception_code(ModbusExceptionCode c) { return {ModbusErrorKind::Exception, c, 0}; }
  static ModbusError invalid_argument() { return {ModbusErrorKind::InvalidArgument, ModbusExceptionCode::None, 0}; }
};

// A short stable name; static storage.
constexpr const char* to_string(ModbusErrorKind k) {
  switch (k) {
    case ModbusErrorKind::Timeout:
      return "timeout";
    case ModbusErrorKind::Disconnected:
      return "disconnected";
    case ModbusErrorKind::Exception:
      return "exception";
    case ModbusErrorKind::Io:
      return "io";
    case ModbusErrorKind::InvalidArgument:
      return "invalid argument";
  }
  return "?";
}

enum class ModbusConnectionState : std::uint8_t {
  Disconnected,  // no link; the next request tries to connect at once
  Connecting,    // a connection attempt is in progress (seen from other threads)
  Connected,     // the link is up
  Backoff,       // the last attempt or request failed; waiting before the next attempt
};

constexpr const char* to_string(ModbusConnectionState s) {
  switch (s) {
    case ModbusConnectionState::Disconnected:
      return "disconnected";
    case ModbusConnectionState::Connecting:
      return "connecting";
    case ModbusConnectionState::Connected:
      return "connected";
    case ModbusConnectionState::Backoff:
      return "backoff";
  }
  return "?";
}

using ModbusStatus = Expected<void, ModbusError>;

// PDU limits.
inline constexpr std::size_t kModbusMaxReadBits = 2000;
inline constexpr std::size_t kModbusMaxReadRegisters = 125;
inline constexpr std::size_t kModbusMaxWriteBits = 1968;
inline constexpr std::size_t kModbusMaxWriteRegisters = 123;

class ModbusMaster {
 public:
  virtual ~ModbusMaster() = default;

  // Function 01: coils [address, address + dest.size()) into dest (0 or 1 each).
  virtual ModbusStatus read_coils(std::uint16_t address, std::span<std::uint8_t> dest) = 0;
  // Function 02: discrete inputs.
  virtual ModbusStatus read_discrete_inputs(std::uint16_t address, std::span<std::uint8_t> dest) = 0;
  // Function 04: input registers.
  virtual ModbusStatus read_input_registers(std::uint16_t address, std::span<std::uint16_t> dest) = 0;
  // Function 03: holding registers.
  virtual ModbusStatus read_holding_registers(std::uint16_t address, std::span<std::uint16_t> dest) = 0;
  // Function 15: coils from src (non-zero = on).
  virtual ModbusStatus write_coils(std::uint16_t address, std::span<const std::uint8_t> src) = 0;
  // Function 06: one holding register.
  virtual ModbusStatus write_register(std::uint16_t address, std::uint16_t value) = 0;
  // Function 16: holding registers from src.
  virtual ModbusStatus write_registers(std::uint16_t address, std::span<const std::uint16_t> src) = 0;

  // Upper bound on the wait for each answer (and for a TCP connect). >= 1 ms.
  virtual void set_response_timeout(Nanos timeout) = 0;

  // Current connection state; safe to call from any thread.
  [[nodiscard]] virtual ModbusConnectionState state() const = 0;

  // Close the link (state Disconnected). The next request reconnects at once.
  virtual void close() = 0;
};

}  // namespace ovicut::hal
