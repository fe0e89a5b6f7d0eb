#include "hal/linux/libmodbus_master.hpp"

#include <arpa/inet.h>
#include <modbus/modbus.h>

#include <algorithm>
#include <cerrno>

namespace ovicut::hal {
namespace {
bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}
void set_timeout(modbus_t* ctx, Nanos t) {
  const Nanos us = std::max<Nanos>(t / 1000, 1000);
  const auto sec = static_cast<std::uint32_t>(us / 1'000'000);
  const auto usec = static_cast<std::uint32_t>(us % 1'000'000);
  modbus_set_response_timeout(ctx, sec, usec);
  modbus_set_byte_timeout(ctx, sec, usec);
}
bool bad_size(std::size_t n, std::size_t max) { return n == 0 || n > max; }
}  // namespace

LibmodbusMaster::LibmodbusMaster(const LibmodbusOptions& options, const Clock& clock)
    : opt_(options), clock_(clock), delay_(options.reconnect_min) {
  if (opt_.reconnect_min <= 0 || opt_.reconnect_max < opt_.reconnect_min)
    throw std::invalid_argument("modbus: reconnect_min must be > 0 and <= reconnect_max");
  if (opt_.unit_id < 0 || opt_.unit_id > 247) throw std::invalid_argument("modbus: unit_id outside 0..247");
  if (opt_.transport == LibmodbusOptions::Transport::Tcp) {
    if (opt_.port <= 0 || opt_.port > 65535) throw std::invalid_argument("modbus: port outside 1..65535");
    if (is_ipv4(opt_.host)) {
      ctx_ = modbus_new_tcp(opt_.host.c_str(), opt_.port);
    } else {
      const std::string service = std::to_string(opt_.port);
      ctx_ = modbus_new_tcp_pi(opt_.host.c_str(), service.c_str());
    }
  } else {
    stream_ = false;
    ctx_ = modbus_new_rtu(opt_.serial_device.c_str(), opt_.baud, opt_.parity, opt_.data_bits, opt_.stop_bits);
  }
  if (ctx_ == nullptr)
    throw std::runtime_error(std::string("modbus: cannot create context: ") + modbus_strerror(errno));
  modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);
  modbus_set_slave(ctx_, opt_.unit_id);
  set_timeout(ctx_, opt_.response_timeout);
}

LibmodbusMaster::~LibmodbusMaster() {
  modbus_close(ctx_);
  modbus_free(ctx_);
}

void LibmodbusMaster::set_response_timeout(Nanos timeout) {
  opt_.response_timeout = timeout;
  set_timeout(ctx_, timeout);
}

void LibmodbusMaster::close() {
  modbus_close(ctx_);
  state_.store(ModbusConnectionState::Disconnected, std::memory_order_release);
}

void LibmodbusMaster::adopt_socket(int fd) {
  modbus_close(ctx_);
  modbus_set_socket(ctx_, fd);
  state_.store(ModbusConnectionState::Connected, std::memory_order_release);
}

void LibmodbusMaster::enter_backoff() {
  modbus_close(ctx_);
  next_attempt_ = clock_.now() + delay_;
  delay_ = std::min(delay_ * 2, opt_.reconnect_max);
  state_.store(ModbusConnectionState::Backoff, std::memory_order_release);
}

ModbusStatus LibmodbusMaster::ensure_link() {
  const auto s = state_.load(std::memory_order_relaxed);
  if (s == ModbusConnectionState::Connected) return {};
  if (s == ModbusConnectionState::Backoff && clock_.now() < next_attempt_)
    return unexpected(ModbusError::disconnected());
  state_.store(ModbusConnectionState::Connecting, std::memory_order_release);
  ++attempts_;
  if (modbus_connect(ctx_) == -1) {
    const int e = errno;
    enter_backoff();
    return unexpected(ModbusError::disconnected(e));
  }
  ++connects_;
  state_.store(ModbusConnectionState::Connected, std::memory_order_release);
  return {};
}

ModbusStatus LibmodbusMaster::fail(int err) {
  if (err > MODBUS_ENOBASE && err <= MODBUS_ENOBASE + 11)  // EMBXILFUN..EMBXGTAR: the slave answered
    return unexpected(ModbusError::exception_code(static_cast<ModbusExceptionCode>(err - MODBUS_ENOBASE)));
  const bool timeout = err == ETIMEDOUT;
  const bool dropped = err == ECONNRESET || err == EPIPE || err == ENOTCONN || err == EBADF || err == ECONNREFUSED;
  if (!stream_ && !dropped) {
    modbus_flush(ctx_);  // RTU: discard what is left on the line, keep the port
  } else {
    enter_backoff();
  }
  if (timeout) return unexpected(ModbusError::timeout());
  if (dropped) return unexpected(ModbusError::disconnected(err));
  return unexpected(ModbusError::io(err));
}

template <typename F>
ModbusStatus LibmodbusMaster::request(F&& f) {
  if (auto link = ensure_link(); !link) return link;
  if (f() == -1) return fail(errno);
  delay_ = opt_.reconnect_min;
  return {};
}

ModbusStatus LibmodbusMaster::read_coils(std::uint16_t address, std::span<std::uint8_t> dest) {
  if (bad_size(dest.size(), kModbusMaxReadBits)) return unexpected(ModbusError::invalid_argument());
  return request([&] { return modbus_read_bits(ctx_, address, static_cast<int>(dest.size()), dest.data()); });
}
ModbusStatus LibmodbusMaster::read_discrete_inputs(std::uint16_t address, std::span<std::uint8_t> dest) {
  if (bad_size(dest.size(), kModbusMaxReadBits)) return unexpected(ModbusError::invalid_argument());
  return request([&] { return modbus_read_input_bits(ctx_, address, static_cast<int>(dest.size()), dest.data()); });
}
ModbusStatus LibmodbusMaster::read_input_registers(std::uint16_t address, std::span<std::uint16_t> dest) {
  if (bad_size(dest.size(), kModbusMaxReadRegisters)) return unexpected(ModbusError::invalid_argument());
  return request(
      [&] { return modbus_read_input_registers(ctx_, address, static_cast<int>(dest.size()), dest.data()); });
}
ModbusStatus LibmodbusMaster::read_holding_registers(std::uint16_t address, std::span<std::uint16_t> dest) {
  if (bad_size(dest.size(), kModbusMaxReadRegisters)) return unexpected(ModbusError::invalid_argument());
  return request([&] { return modbus_read_registers(ctx_, address, static_cast<int>(dest.size()), dest.data()); });
}
ModbusStatus LibmodbusMaster::write_coils(std::uint16_t address, std::span<const std::uint8_t> src) {
  if (bad_size(src.size(), kModbusMaxWriteBits)) return unexpected(ModbusError::invalid_argument());
  return request([&] { return modbus_write_bits(ctx_, address, static_cast<int>(src.size()), src.data()); });
}
ModbusStatus LibmodbusMaster::write_register(std::uint16_t address, std::uint16_t value) {
  return request([&] { return modbus_write_register(ctx_, address, value); });
}
ModbusStatus LibmodbusMaster::write_registers(std::uint16_t address, std::span<const std::uint16_t> src) {
  if (bad_size(src.size(), kModbusMaxWriteRegisters)) return unexpected(ModbusError::invalid_argument());
  return request([&] { return modbus_write_registers(ctx_, address, static_cast<int>(src.size()), src.data()); });
}

}  // namespace ovicut::hal
