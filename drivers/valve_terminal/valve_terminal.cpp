#include "drivers/valve_terminal/valve_terminal.hpp"

#include <stdexcept>

#include "hal/linux/libmodbus_master.hpp"

namespace ovicut::drivers {

ValveTerminal::ValveTerminal(hal::ModbusMaster& master, const config::ValveTerminalConfig& cfg,
                             const config::CarcassIdConfig& carcass_id, const hal::Clock& clock)
    : master_(master),
      cfg_(cfg),
      read_carcass_id_(carcass_id.source == config::CarcassIdSource::Register),
      carcass_register_(carcass_id.register_address),
      clock_(clock),
      poll_(hal::ms_to_ns(cfg.poll_period_ms)),
      heartbeat_period_(hal::ms_to_ns(cfg.heartbeat_period_ms)),
      stale_(hal::ms_to_ns(cfg.stale_ms)) {
  const auto& m = cfg.map;
  if (cfg.poll_period_ms <= 0 || cfg.heartbeat_period_ms <= 0 || cfg.stale_ms <= 0)
    throw std::invalid_argument("valve_terminal: poll_period_ms, heartbeat_period_ms and stale_ms must be > 0");
  if (cfg.heartbeat_period_ms >= 1000)
    throw std::invalid_argument("valve_terminal: heartbeat_period_ms must be < 1000 (the terminal's watchdog is 1 s)");
  for (auto a : {m.clamp1_closed, m.clamp1_opened, m.clamp2_closed, m.clamp2_opened, m.carcass_present, m.estop_ok,
                 m.guard_ok, m.cutter_running})
    di_plan_.add(a);
  for (auto a : {m.supply_pressure, m.clamp1_pressure, m.clamp2_pressure}) ir_plan_.add(a);
  for (auto a : {m.clamp1_close, m.clamp1_open, m.clamp2_close, m.clamp2_open, m.cutter_on}) coil_plan_.add(a);
  di_plan_.build(false);
  ir_plan_.build(false);
  if (!coil_plan_.build(true)) throw std::invalid_argument("valve_terminal.map: two coils share one address");
  if (read_carcass_id_ && carcass_register_ == m.heartbeat)
    throw std::invalid_argument("carcass_id.register_address: is the heartbeat register");
  master_.set_response_timeout(hal::ms_to_ns(cfg.response_timeout_ms));
}

ValveTerminal::~ValveTerminal() { stop_thread(); }

bool ValveTerminal::start_thread() {
  if (running_.load()) return false;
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

hal::ModbusStatus ValveTerminal::exchange_once(hal::Nanos now) { return exchange(now, false); }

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

  auto di = [&](std::uint16_t a) { return di_buf_[di_plan_.index_of(a)] != 0; };
  auto ir = [&](std::uint16_t a) { return ir_buf_[ir_plan_.index_of(a)]; };
  VtInputs v{};
  v.valid = true;
  v.stamp = now;
  v.clamp_closed[0] = di(m.clamp1_closed);
  v.clamp_open[0] = di(m.clamp1_opened);
  v.clamp_closed[1] = di(m.clamp2_closed);
  v.clamp_open[1] = di(m.clamp2_opened);
  v.carcass_present = di(m.carcass_present);
  v.estop_ok = di(m.estop_ok);
  v.guard_ok = di(m.guard_ok);
  v.cutter_running = di(m.cutter_running);
  v.supply_kpa = ir(m.supply_pressure);
  v.clamp_kpa[0] = ir(m.clamp1_pressure);
  v.clamp_kpa[1] = ir(m.clamp2_pressure);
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
  coil_buf_[coil_plan_.index_of(m.clamp1_close)] = o.clamp_close[0] ? 1 : 0;
  coil_buf_[coil_plan_.index_of(m.clamp1_open)] = o.clamp_open[0] ? 1 : 0;
  coil_buf_[coil_plan_.index_of(m.clamp2_close)] = o.clamp_close[1] ? 1 : 0;
  coil_buf_[coil_plan_.index_of(m.clamp2_open)] = o.clamp_open[1] ? 1 : 0;
  coil_buf_[coil_plan_.index_of(m.cutter_on)] = o.cutter_on ? 1 : 0;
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
