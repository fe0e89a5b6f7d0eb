#pragma once
// ValveTerminal: exchanges the process image (process_image.hpp) with the
// valve terminal through a hal::ModbusMaster, by the addresses of
// config::ModbusMap (interfaces.md, default Modbus map).
//
// One exchange: read the discrete inputs, the input registers and (carcass id
// source = register) the carcass-id holding register, one request per run of
// consecutive addresses; publish the inputs; write the coils from the latest
// outputs; write the heartbeat holding register when heartbeat_period_ms has
// passed since its last write (a counter + 1, so it changes at least every
// heartbeat period; the terminal's watchdog switches every coil off after 1 s
// without a change). The first failed request ends the exchange and publishes
// the inputs as invalid.
//
// Two modes, never both at once:
// - start_thread(): an I/O thread (the only user of the master) runs one
//   exchange every poll_period_ms. The control cycle calls inputs() and
//   set_outputs() from its own thread: both go through seqlocks, never wait,
//   never allocate, never touch the bus. If the cycle stops calling
//   set_outputs() for longer than stale_ms, the I/O thread writes every coil
//   off (a stalled cycle must not leave the cutter running).
// - exchange_once(now): the same exchange in the caller's thread, for
//   simulated time (ManualClock, VirtualModbusMaster).
//
// inputs() returns the latest snapshot with valid = false while the terminal
// is unreachable, before the first read, or when the snapshot is older than
// stale_ms by the injected clock. Outputs are levels: after a reconnect the
// coils get the cycle's current outputs, never a replay of an old pulse.
//
// Lifecycle (drivers/driver_error.hpp): the constructor stores the
// configuration and does nothing else; configure() refuses a map the driver
// cannot serve (an address with no place in the exchange, two coils on one
// address, the carcass-id register on the heartbeat register, bad periods)
// and sets the master's response timeout. Until it succeeds, start_thread()
// answers false and exchange_once() an InvalidArgument error.
//
// Memory: everything at construction and configure() (start_thread creates
// the thread); an exchange allocates nothing.
#include <atomic>
#include <cstdint>
#include <thread>

#include "algo/base/expected.hpp"
#include "config/cell_config.hpp"
#include "drivers/driver_error.hpp"
#include "drivers/valve_terminal/process_image.hpp"
#include "drivers/valve_terminal/seqlock.hpp"
#include "drivers/valve_terminal/table_plan.hpp"
#include "hal/clock.hpp"
#include "hal/modbus_master.hpp"

namespace ovicut::hal {
struct LibmodbusOptions;
}

namespace ovicut::drivers {

struct ValveTerminalStats {
  std::uint64_t exchanges = 0;
  std::uint64_t failures = 0;
  std::uint16_t heartbeat = 0;                                 // last heartbeat value written
  hal::ModbusErrorKind last_error = hal::ModbusErrorKind::Io;  // meaningful when failures > 0
};

class ValveTerminal {
 public:
  ValveTerminal(hal::ModbusMaster& master, const config::ValveTerminalConfig& cfg,
                const config::CarcassIdConfig& carcass_id, const hal::Clock& clock);
  ~ValveTerminal();  // stops the thread
  ValveTerminal(const ValveTerminal&) = delete;
  ValveTerminal& operator=(const ValveTerminal&) = delete;

  // Start-up, once: check the map and the periods (see above).
  Expected<void, DriverError> configure();

  // Thread mode. start_thread() returns false if the thread is already running.
  bool start_thread();
  // Bounded: returns within one poll period plus one request (<= ~2 timeouts).
  void stop_thread();
  [[nodiscard]] bool running() const { return running_.load(std::memory_order_acquire); }

  // Lockstep mode: one exchange now (the driver's step); returns its first
  // error, if any.
  hal::ModbusStatus exchange_once(hal::Nanos now);

  // Either mode, any thread, non-blocking.
  [[nodiscard]] VtInputs inputs() const;
  void set_outputs(const VtOutputs& out);  // single writer: the control cycle
  [[nodiscard]] ValveTerminalStats stats() const;
  [[nodiscard]] hal::ModbusConnectionState link_state() const { return master_.state(); }
  [[nodiscard]] hal::Nanos stale_after() const { return stale_; }

 private:
  hal::ModbusStatus exchange(hal::Nanos now, bool check_output_age);
  void publish_invalid(hal::Nanos now);
  void thread_main();

  hal::ModbusMaster& master_;
  config::ValveTerminalConfig cfg_;
  bool read_carcass_id_;
  std::uint16_t carcass_register_;
  const hal::Clock& clock_;
  hal::Nanos poll_, heartbeat_period_, stale_;
  bool configured_ = false;

  static constexpr std::size_t kDiSignals = 8, kIrSignals = 3, kCoilSignals = 5;
  TablePlan<kDiSignals> di_plan_;
  TablePlan<kIrSignals> ir_plan_;
  TablePlan<kCoilSignals> coil_plan_;
  // Position of each signal in the buffers, in the order of the map's keys.
  std::array<std::size_t, kDiSignals> di_ix_{};
  std::array<std::size_t, kIrSignals> ir_ix_{};
  std::array<std::size_t, kCoilSignals> coil_ix_{};
  std::array<std::uint8_t, 8> di_buf_{};
  std::array<std::uint16_t, 3> ir_buf_{};
  std::array<std::uint8_t, 5> coil_buf_{};

  SeqLock<VtInputs> in_;
  SeqLock<VtOutputs> out_;
  VtInputs last_{};  // I/O side copy, the last values read

  // I/O side state
  std::uint16_t heartbeat_ = 0;
  hal::Nanos last_heartbeat_ = 0;
  bool heartbeat_due_ = true;
  std::uint64_t out_seq_seen_ = 0;
  hal::Nanos out_seq_since_ = 0;

  std::atomic<std::uint64_t> exchanges_{0}, failures_{0};
  std::atomic<std::uint16_t> heartbeat_written_{0};
  std::atomic<hal::ModbusErrorKind> last_error_{hal::ModbusErrorKind::Io};

  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The master's options from the configuration (the HAL knows no config).
hal::LibmodbusOptions libmodbus_options(const config::ValveTerminalConfig& cfg);

}  // namespace ovicut::drivers
