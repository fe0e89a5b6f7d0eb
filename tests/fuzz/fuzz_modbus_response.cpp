// libFuzzer target: the valve-terminal exchange's decoding of Modbus TCP
// responses: drivers::ValveTerminal over hal::LibmodbusMaster (libmodbus
// parses each response: MBAP header, function, byte count, exception), and
// the driver maps the tables into the process image.
//
// Input: byte 0 bit 0 picks the carcass-id source (register: one more read);
// the rest is the byte stream the "terminal" sends, written in full into the
// far end of a socketpair before the exchange starts and then closed, so the
// master never waits: it reads what is there, then sees the end of the
// stream. A new master and driver per input (libmodbus's transaction ids
// start at 1 again: the seeds' responses match).
// Properties: the exchange ends (no hang), the inputs are valid exactly when
// it succeeded, a success consumed a response to every request.
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/linux/libmodbus_master.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 8192) return 0;  // a socket buffer holds it without blocking
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) std::abort();
  if (::write(sv[1], data + 1, size - 1) != static_cast<ssize_t>(size - 1)) std::abort();
  ::shutdown(sv[1], SHUT_WR);

  ovicut::hal::ManualClock clock(1'000'000'000);
  ovicut::config::ValveTerminalConfig cfg;
  ovicut::config::CarcassIdConfig carcass;
  if ((data[0] & 1) != 0) carcass.source = ovicut::config::CarcassIdSource::Register;
  ovicut::hal::LibmodbusMaster master(ovicut::drivers::libmodbus_options(cfg), clock);
  ovicut::drivers::ValveTerminal vt(master, cfg, carcass, clock);
  if (!vt.configure()) std::abort();  // the default map always configures
  master.adopt_socket(sv[0]);         // the master closes it (failure or close())
  const auto status = vt.exchange_once(clock.now());
  const auto in = vt.inputs();
  if (static_cast<bool>(status) != in.valid) std::abort();
  if (status && vt.stats().heartbeat != 1) std::abort();  // the first exchange writes the heartbeat 1
  master.close();
  ::close(sv[1]);
  return 0;
}
