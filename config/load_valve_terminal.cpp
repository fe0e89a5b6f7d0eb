#include <set>

#include "config/load_sections.hpp"

namespace ovicut::config::detail {
namespace {

// Addresses within one Modbus table must differ: two signals on one coil
// would make a close pulse also an open pulse.
void require_distinct(Section& s, std::initializer_list<std::pair<const char*, std::uint16_t>> keys) {
  std::set<std::uint16_t> used;
  for (const auto& [k, a] : keys) {
    if (!used.insert(a).second)
      s.fail(k, "address " + std::to_string(a) + " is used twice in its table (expected distinct addresses)");
  }
}

void load_map(Section s, ModbusMap& m) {
  Section c = s.table("coils");
  m.clamp1_close = c.address("clamp1_close");
  m.clamp1_open = c.address("clamp1_open");
  m.clamp2_close = c.address("clamp2_close");
  m.clamp2_open = c.address("clamp2_open");
  m.cutter_on = c.address("cutter_on");
  require_distinct(c, {{"clamp1_close", m.clamp1_close},
                       {"clamp1_open", m.clamp1_open},
                       {"clamp2_close", m.clamp2_close},
                       {"clamp2_open", m.clamp2_open},
                       {"cutter_on", m.cutter_on}});
  c.finish();
  Section d = s.table("discrete_inputs");
  m.clamp1_closed = d.address("clamp1_closed");
  m.clamp1_opened = d.address("clamp1_open");
  m.clamp2_closed = d.address("clamp2_closed");
  m.clamp2_opened = d.address("clamp2_open");
  m.carcass_present = d.address("carcass_present");
  m.estop_ok = d.address("estop_ok");
  m.guard_ok = d.address("guard_ok");
  m.cutter_running = d.address("cutter_running");
  require_distinct(d, {{"clamp1_closed", m.clamp1_closed},
                       {"clamp1_open", m.clamp1_opened},
                       {"clamp2_closed", m.clamp2_closed},
                       {"clamp2_open", m.clamp2_opened},
                       {"carcass_present", m.carcass_present},
                       {"estop_ok", m.estop_ok},
                       {"guard_ok", m.guard_ok},
                       {"cutter_running", m.cutter_running}});
  d.finish();
  Section r = s.table("input_registers");
  m.supply_pressure = r.address("supply_pressure");
  m.clamp1_pressure = r.address("clamp1_pressure");
  m.clamp2_pressure = r.address("clamp2_pressure");
  require_distinct(r, {{"supply_pressure", m.supply_pressure},
                       {"clamp1_pressure", m.clamp1_pressure},
                       {"clamp2_pressure", m.clamp2_pressure}});
  r.finish();
  Section h = s.table("holding_registers");
  m.heartbeat = h.address("heartbeat");
  h.finish();
  s.finish();
}

}  // namespace

void load_valve_terminal(Section s, ValveTerminalConfig& v) {
  v.transport = s.choice("transport", {"tcp", "rtu"}) == 0 ? ModbusTransport::Tcp : ModbusTransport::Rtu;
  v.host = s.string("host");
  v.port = s.int32("port", 1, 65535);
  v.serial_device = s.string("serial_device");
  v.baud = s.int32("baud", 1200, 4000000);
  v.parity = "NEO"[s.choice("parity", {"N", "E", "O"})];
  v.data_bits = s.int32("data_bits", 7, 8);
  v.stop_bits = s.int32("stop_bits", 1, 2);
  v.unit_id = s.int32("unit_id", 1, 247);
  v.pulse_ms = s.int32("pulse_ms", 20, 2000);
  v.stroke_timeout_ms = s.int32("stroke_timeout_ms", 100, 30000);
  if (v.stroke_timeout_ms <= v.pulse_ms)
    s.fail("stroke_timeout_ms", "must exceed pulse_ms (expected a timeout longer than the pulse)");
  v.settle_ms = s.int32("settle_ms", 0, 30000);
  v.min_clamp_pressure_kpa = s.int32("min_clamp_pressure_kpa", 0, 2000);
  v.min_supply_pressure_kpa = s.int32("min_supply_pressure_kpa", 0, 2000);
  v.response_timeout_ms = s.int32("response_timeout_ms", 1, 10000);
  v.poll_period_ms = s.int32("poll_period_ms", 1, 1000);
  v.heartbeat_period_ms = s.int32("heartbeat_period_ms", 1, 100);
  v.stale_ms = s.int32("stale_ms", 1, 10000);
  if (v.stale_ms <= v.poll_period_ms)
    s.fail("stale_ms", "must exceed poll_period_ms (expected inputs to go stale only after a missed poll)");
  v.reconnect_min_ms = s.int32("reconnect_min_ms", 1, 60000);
  v.reconnect_max_ms = s.int32("reconnect_max_ms", 1, 600000);
  if (v.reconnect_max_ms < v.reconnect_min_ms)
    s.fail("reconnect_max_ms", "is below reconnect_min_ms (expected max >= min)");
  load_map(s.table("map"), v.map);
  s.finish();
}

}  // namespace ovicut::config::detail
