#include "sim/valve_terminal/virtual_modbus_master.hpp"

#include <algorithm>

namespace ovicut::sim {

using hal::ModbusError;
using hal::ModbusStatus;

ModbusStatus VirtualModbusMaster::admit(std::size_t address, std::size_t n, std::size_t max, std::size_t table) {
  if (n == 0 || n > max) return unexpected(ModbusError::invalid_argument());
  ++requests_;
  if (m_.active(VtFault::ConnectionDrop)) {
    state_.store(hal::ModbusConnectionState::Backoff);
    return unexpected(ModbusError::disconnected());
  }
  state_.store(hal::ModbusConnectionState::Connected);
  if (m_.active(VtFault::SlowResponses)) return unexpected(ModbusError::timeout());
  if (address + n > table) return unexpected(ModbusError::exception_code(hal::ModbusExceptionCode::IllegalDataAddress));
  return {};
}

ModbusStatus VirtualModbusMaster::read_coils(std::uint16_t address, std::span<std::uint8_t> dest) {
  auto s = admit(address, dest.size(), hal::kModbusMaxReadBits, ValveTerminalModel::kBits);
  if (s) std::copy_n(m_.coils.begin() + address, dest.size(), dest.begin());
  return s;
}
ModbusStatus VirtualModbusMaster::read_discrete_inputs(std::uint16_t address, std::span<std::uint8_t> dest) {
  auto s = admit(address, dest.size(), hal::kModbusMaxReadBits, ValveTerminalModel::kBits);
  if (s) std::copy_n(m_.discrete_inputs.begin() + address, dest.size(), dest.begin());
  return s;
}
ModbusStatus VirtualModbusMaster::read_input_registers(std::uint16_t address, std::span<std::uint16_t> dest) {
  auto s = admit(address, dest.size(), hal::kModbusMaxReadRegisters, ValveTerminalModel::kRegisters);
  if (s) std::copy_n(m_.input_registers.begin() + address, dest.size(), dest.begin());
  return s;
}
ModbusStatus VirtualModbusMaster::read_holding_registers(std::uint16_t address, std::span<std::uint16_t> dest) {
  auto s = admit(address, dest.size(), hal::kModbusMaxReadRegisters, ValveTerminalModel::kRegisters);
  if (s) std::copy_n(m_.holding_registers.begin() + address, dest.size(), dest.begin());
  return s;
}
ModbusStatus VirtualModbusMaster::write_coils(std::uint16_t address, std::span<const std::uint8_t> src) {
  auto s = admit(address, src.size(), hal::kModbusMaxWriteBits, ValveTerminalModel::kBits);
  if (s)
    for (std::size_t i = 0; i < src.size(); ++i) m_.coils[address + i] = src[i] != 0 ? 1 : 0;
  return s;
}
ModbusStatus VirtualModbusMaster::write_register(std::uint16_t address, std::uint16_t value) {
  auto s = admit(address, 1, 1, ValveTerminalModel::kRegisters);
  if (s) m_.holding_registers[address] = value;
  return s;
}
ModbusStatus VirtualModbusMaster::write_registers(std::uint16_t address, std::span<const std::uint16_t> src) {
  auto s = admit(address, src.size(), hal::kModbusMaxWriteRegisters, ValveTerminalModel::kRegisters);
  if (s) std::copy_n(src.begin(), src.size(), m_.holding_registers.begin() + address);
  return s;
}

}  // namespace ovicut::sim
