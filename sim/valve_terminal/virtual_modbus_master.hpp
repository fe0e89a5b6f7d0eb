#pragma once
// VirtualModbusMaster: hal::ModbusMaster served directly from a
// ValveTerminalModel's tables, no socket, no thread, no clock: for the cell's
// fault matrix in simulated time. The caller steps the model.
//
// Behaves like the real master seen from the driver:
// - connection_drop active: every request fails with Disconnected and the
//   state is Backoff; once cleared the next request "reconnects" at once.
// - slow_responses active: every request fails with Timeout.
// - an address range beyond the model's tables: Exception(IllegalDataAddress).
// - sizes outside the PDU limits: InvalidArgument.
// It holds a reference to the model (which must outlive it).
#include <atomic>
#include <cstdint>

#include "hal/modbus_master.hpp"
#include "sim/valve_terminal/valve_terminal_model.hpp"

namespace ovicut::sim {

class VirtualModbusMaster final : public hal::ModbusMaster {
 public:
  explicit VirtualModbusMaster(ValveTerminalModel& model) : m_(model) {}

  hal::ModbusStatus read_coils(std::uint16_t address, std::span<std::uint8_t> dest) override;
  hal::ModbusStatus read_discrete_inputs(std::uint16_t address, std::span<std::uint8_t> dest) override;
  hal::ModbusStatus read_input_registers(std::uint16_t address, std::span<std::uint16_t> dest) override;
  hal::ModbusStatus read_holding_registers(std::uint16_t address, std::span<std::uint16_t> dest) override;
  hal::ModbusStatus write_coils(std::uint16_t address, std::span<const std::uint8_t> src) override;
  hal::ModbusStatus write_register(std::uint16_t address, std::uint16_t value) override;
  hal::ModbusStatus write_registers(std::uint16_t address, std::span<const std::uint16_t> src) override;
  void set_response_timeout(hal::Nanos timeout) override { timeout_ = timeout; }
  [[nodiscard]] hal::ModbusConnectionState state() const override { return state_.load(); }
  void close() override { state_.store(hal::ModbusConnectionState::Disconnected); }

  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] hal::Nanos response_timeout() const { return timeout_; }

 private:
  hal::ModbusStatus admit(std::size_t address, std::size_t n, std::size_t max, std::size_t table);

  ValveTerminalModel& m_;
  std::atomic<hal::ModbusConnectionState> state_{hal::ModbusConnectionState::Disconnected};
  hal::Nanos timeout_ = hal::ms_to_ns(50);
  std::uint64_t requests_ = 0;
};

}  // namespace ovicut::sim
