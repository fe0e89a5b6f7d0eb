#include "drivers/valve_terminal/valve_terminal.hpp"

#include <array>

#include "hal/linux/libmodbus_master.hpp"

namespace ovicut::drivers {
namespace {

template <std::size_t N, std::size_t K>
Expected<void, DriverError> resolve(const TablePlan<N>& plan, const std::array<std::uint16_t, K>& addresses,
                                    std::array<std::size_t, K>& ix, const char* what) {
  for (std::size_t k = 0; k < K; ++k) {
    const auto at = plan.find(addresses[k]);
    if (!at)
      return unexpected(DriverError::make(DriverErrorCode::UnmappedAddress,
                                          "valve_terminal.map: %s address %u has no place in the exchange", what,
                                          static_cast<unsigned>(addresses[k])));
    ix[k] = *at;
  }
  return {};
}

}  // namespace

ValveTerminal::ValveTerminal(hal::ModbusMaster& master, const config::ValveTerminalConfig& cfg,
                             const config::CarcassIdConfig& carcass_id, const hal::Clock& clock)
    : master_(master),
      cfg_(cfg),
      read_carcass_id_(carcass_id.source == config::CarcassIdSource::Register),
      carcass_register_(carcass_id.register_address),
      clock_(clock),
      poll_(hal::ms_to_ns(cfg.poll_period_ms)),
      heartbeat_period_(hal::ms_to_ns(cfg.heartbeat_period_ms)),
      stale_(hal::ms_to_ns(cfg.stale_ms)) {}

Expected<void, DriverError> ValveTerminal::configure() {
  if (configured_) return {};
  const auto& m = cfg_.map;
  if (cfg_.poll_period_ms <= 0 || cfg_.heartbeat_period_ms <= 0 || cfg_.stale_ms <= 0)
    return unexpected(DriverError::make(
        DriverErrorCode::BadSetting, "valve_terminal: poll_period_ms, heartbeat_period_ms and stale_ms must be > 0"));
  if (cfg_.heartbeat_period_ms >= 1000)
    return unexpected(
        DriverError::make(DriverErrorCode::BadSetting,
                          "valve_terminal: heartbeat_period_ms must be < 1000 (the terminal's watchdog is 1 s)"));
  const std::array<std::uint16_t, kDiSignals> di{m.clamp1_closed,   m.clamp1_opened, m.clamp2_closed, m.clamp2_opened,
                                                 m.carcass_present, m.estop_ok,      m.guard_ok,      m.cutter_running};
  const std::array<std::uint16_t, kIrSignals> ir{m.supply_pressure, m.clamp1_pressure, m.clamp2_pressure};
  const std::array<std::uint16_t, kCoilSignals> coil{m.clamp1_close, m.clamp1_open, m.clamp2_close, m.clamp2_open,
                                                     m.cutter_on};
  for (auto a : di) (void)di_plan_.add(a);
  for (auto a : ir) (void)ir_plan_.add(a);
  for (auto a : coil) (void)coil_plan_.add(a);
  if (!di_plan_.build(false) || !ir_plan_.build(false))
    return unexpected(
        DriverError::make(DriverErrorCode::Capacity, "valve_terminal.map: more inputs than the exchange holds"));
  if (!coil_plan_.build(true))
    return unexpected(
        DriverError::make(DriverErrorCode::AddressClash, "valve_terminal.map: two coils share one address"));
  // Every signal's position in the exchange, resolved once: the cycle never
  // looks an address up, and an address without a position stops start-up.
  if (auto r = resolve(di_plan_, di, di_ix_, "input"); !r) return r;
  if (auto r = resolve(ir_plan_, ir, ir_ix_, "input register"); !r) return r;
  if (auto r = resolve(coil_plan_, coil, coil_ix_, "coil"); !r) return r;
  if (read_carcass_id_ && carcass_register_ == m.heartbeat)
    return unexpected(
        DriverError::make(DriverErrorCode::AddressClash, "carcass_id.register_address: is the heartbeat register"));
  master_.set_response_timeout(hal::ms_to_ns(cfg_.response_timeout_ms));
  configured_ = true;
  return {};
}

ValveTerminal::~ValveTerminal() { stop_thread(); }

bool ValveTerminal::start_thread() {
  if (!configured_ || running_.load()) return false;
  stop_.store(false);
  out_seq_seen_ = out_.sequence();
  out_seq_since_ = clock_.now();
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { thread_main(); });
  return true;
}

void ValveTerminal::stop_thread() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  running_.store(false, std::memory_order_release);
}

void ValveTerminal::thread_main() {
  while (!stop_.load(std::memory_order_acquire)) {
    const hal::Nanos t0 = clock_.now();
    (void)exchange(t0, true);
    const hal::Nanos left = t0 + poll_ - clock_.now();
    if (left > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(left));
  }
}

hal::ModbusStatus ValveTerminal::exchange_once(hal::Nanos now) {
  if (!configured_) return unexpected(hal::ModbusError::invalid_argument());
  return exchange(now, false);
}

VtInputs ValveTerminal::inputs() const {
  VtInputs v{};
  if (!in_.read(v)) return VtInputs{};  // a write kept overlapping: report invalid, never wait
  if (v.valid && clock_.now() - v.stamp > stale_) v.valid = false;
  return v;
}

void ValveTerminal::set_outputs(const VtOutputs& out) { out_.write(out); }

ValveTerminalStats ValveTerminal::stats() const {
  return {exchanges_.load(), failures_.load(), heartbeat_written_.load(), last_error_.load()};
}

void ValveTerminal::publish_invalid(hal::Nanos now) {
  VtInputs v = last_;
  v.valid = false;
  v.stamp = now;
  in_.write(v);
}

hal::ModbusStatus ValveTerminal::exchange(hal::Nanos now, bool check_output_age) {
  exchanges_.fetch_add(1, std::memory_order_relaxed);
  auto failed = [&](const hal::ModbusStatus& s) {
    failures_.fetch_add(1, std::memory_order_relaxed);
    last_error_.store(s.error().kind, std::memory_order_relaxed);
    publish_invalid(now);
    heartbeat_due_ = true;  // rewrite it as soon as the link is back
    return s;
  };
  const auto& m = cfg_.map;

  for (std::size_t r = 0; r < di_plan_.run_count(); ++r) {
    const auto& run = di_plan_.run(r);
    if (auto s = master_.read_discrete_inputs(run.start, std::span(di_buf_.data() + run.offset, run.count)); !s)
      return failed(s);
  }
  for (std::size_t r = 0; r < ir_plan_.run_count(); ++r) {
    const auto& run = ir_plan_.run(r);
    if (auto s = master_.read_input_registers(run.start, std::span(ir_buf_.data() + run.offset, run.count)); !s)
      return failed(s);
  }
  std::uint16_t carcass = 0;
  if (read_carcass_id_) {
    if (auto s = master_.read_holding_registers(carcass_register_, std::span(&carcass, 1)); !s) return failed(s);
  }

  auto di = [&](std::size_t k) { return di_buf_[di_ix_[k]] != 0; };
  auto ir = [&](std::size_t k) { return ir_buf_[ir_ix_[k]]; };
  VtInputs v{};
  v.valid = true;
  v.stamp = now;
  v.clamp_closed[0] = di(0);
  v.clamp_open[0] = di(1);
  v.clamp_closed[1] = di(2);
  v.clamp_open[1] = di(3);
  v.carcass_present = di(4);
  v.estop_ok = di(5);
  v.guard_ok = di(6);
  v.cutter_running = di(7);
  v.supply_kpa = ir(0);
  v.clamp_kpa[0] = ir(1);
  v.clamp_kpa[1] = ir(2);
  v.carcass_id = carcass;
  last_ = v;
  in_.write(v);

  VtOutputs o{};
  (void)out_.read(o, 16);  // a torn read leaves o all-off, the safe value
  if (check_output_age) {
    const std::uint64_t seq = out_.sequence();
    if (seq != out_seq_seen_) {
      out_seq_seen_ = seq;
      out_seq_since_ = now;
    } else if (now - out_seq_since_ > stale_) {
      o = VtOutputs{};  // the cycle has stopped: switch everything off
    }
  }
  coil_buf_[coil_ix_[0]] = o.clamp_close[0] ? 1 : 0;
  coil_buf_[coil_ix_[1]] = o.clamp_open[0] ? 1 : 0;
  coil_buf_[coil_ix_[2]] = o.clamp_close[1] ? 1 : 0;
  coil_buf_[coil_ix_[3]] = o.clamp_open[1] ? 1 : 0;
  coil_buf_[coil_ix_[4]] = o.cutter_on ? 1 : 0;
  for (std::size_t r = 0; r < coil_plan_.run_count(); ++r) {
    const auto& run = coil_plan_.run(r);
    if (auto s =
            master_.write_coils(run.start, std::span<const std::uint8_t>(coil_buf_.data() + run.offset, run.count));
        !s)
      return failed(s);
  }

  if (heartbeat_due_ || now - last_heartbeat_ >= heartbeat_period_) {
    const auto next = static_cast<std::uint16_t>(heartbeat_ + 1);
    if (auto s = master_.write_register(m.heartbeat, next); !s) return failed(s);
    heartbeat_ = next;
    last_heartbeat_ = now;
    heartbeat_due_ = false;
    heartbeat_written_.store(next, std::memory_order_relaxed);
  }
  return {};
}

hal::LibmodbusOptions libmodbus_options(const config::ValveTerminalConfig& cfg) {
  hal::LibmodbusOptions o;
  o.transport = cfg.transport == config::ModbusTransport::Tcp ? hal::LibmodbusOptions::Transport::Tcp
                                                              : hal::LibmodbusOptions::Transport::Rtu;
  o.host = cfg.host;
  o.port = cfg.port;
  o.serial_device = cfg.serial_device;
  o.baud = cfg.baud;
  o.parity = cfg.parity;
  o.data_bits = cfg.data_bits;
  o.stop_bits = cfg.stop_bits;
  o.unit_id = cfg.unit_id;
  o.response_timeout = hal::ms_to_ns(cfg.response_timeout_ms);
  o.reconnect_min = hal::ms_to_ns(cfg.reconnect_min_ms);
  o.reconnect_max = hal::ms_to_ns(cfg.reconnect_max_ms);
  return o;
}

}  // namespace ovicut::drivers
