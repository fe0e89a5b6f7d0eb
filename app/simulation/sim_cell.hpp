#pragma once
// SimCell: the whole cell on simulated hardware, in simulated time: the Cell
// (app/cell) with its real drivers, the valve-terminal simulator behind a
// real Modbus TCP server on 127.0.0.1 (or in process, for the fault matrix),
// both robot simulators on the virtual CAN bus, the scanner and carcass
// models, and the plant monitor (sim/plant_monitor) that judges the interlock
// table from the simulated plant alone.
//
// One step() advances simulated time by the control period: the devices
// first, then one Modbus exchange in lockstep, then the Cell's cycle. The
// "operator" resets and starts the cell; nobody answers a Hold, so a carcass
// that ends Held is reported aborted and the run ends.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cell/cell.hpp"
#include "app/journal/journal.hpp"
#include "config/cell_config.hpp"
#include "sim/plant_monitor/plant_monitor.hpp"

namespace ovicut::mqtt {
class MqttSession;
}
namespace ovicut::sim {
class RobotSimulator;
}

namespace ovicut::simulation {

enum class SimValveTerminal { Tcp, InProcess, External };

struct SimFault {
  std::string name;                     // a simulator fault (sim_faults.hpp)
  app::Phase phase = app::Phase::None;  // injected when the cycle first enters it (None: at start)
  std::uint32_t carcass = 1;            // on this carcass (1-based)
};

struct SimRunOptions {
  std::uint32_t carcasses = 1;
  std::vector<SimFault> faults;
  SimValveTerminal valve_terminal = SimValveTerminal::Tcp;
  std::string external_host;  // External
  int external_port = 502;
  bool realtime = false;
  std::string out_dir;   // plan files, calib.json, journal; "" for none (tests)
  std::string journal;   // journal path; "" for none
  bool progress = true;  // one line per phase on stderr
  double max_sim_s_per_carcass = 900;
  std::uint64_t seed = 0;             // 0: cfg.sim.seed
  bool recover_from_journal = false;  // read the journal at start (crash recovery)
  // Called after every step (tests: monitors, fault injection, kill points).
  std::function<void(class SimCell&)> on_step;
  // Called right before and after every Cell::step() on the cycle's thread
  // (tests: the allocation counter).
  void (*before_cycle)() = nullptr;
  void (*after_cycle)() = nullptr;
  // Calibration mode: the cell's first Start runs its calibration
  // (C1) instead of production and the run ends when the cell is Complete.
  // The hook is empty when carcasses is 0; a carcass hangs there otherwise
  // (the calibration must then be refused). calib.json goes to
  // calibration_file ("": out_dir/calib.json; neither: [calibration] file).
  bool calibrate = false;
  // With calibrate: the plant is set for it (an empty hook, the monitor's
  // calibration rules) but the cell is not told; the operator's Calibrate
  // command (ctl, HMI, a test's on_step) asks for it.
  bool calibrate_on_command = false;
  std::string calibration_file;
  // Production with this calibration (e.g. from the cell's calibration mode)
  // instead of one from the calibration sample generator.
  struct Calibration {
    Pose X, Y;
  };
  std::optional<Calibration> calibration;
  // Somebody else is the operator (the HMI through on_step): no automatic
  // Reset/Start/Stop, no end on a resting state or a time limit; the run ends
  // when *stop becomes true.
  bool external_operator = false;
  const std::atomic<bool>* stop = nullptr;
  // Mutation tests only (app/safety): a deliberately broken controller.
  const app::InterlockMutation* mutation = nullptr;
  bool stop_on_violation = false;  // end the run at the plant monitor's first violation
};

struct SimRunResult {
  std::vector<app::CarcassResult> carcasses;
  std::uint64_t interlock_violations = 0;
  std::vector<std::string> violations;  // the first few, as text
  std::array<std::uint64_t, sim::kPlantRuleCount> violations_by_rule{};
  std::vector<sim::Reaction> reactions;  // must-stop episodes and their measured reactions
  sim::PlantCoverage coverage;           // what the plant monitor could not see
  std::uint64_t cut_retracts = 0;        // Retract moves of the cutting robot (blade out of the carcass)
  std::uint64_t steps = 0;
  double sim_seconds = 0;
  double wall_seconds = 0;
  std::vector<double> step_compute_us;  // reserved; one per step when measuring
  bool ended_held = false;
  bool ok = false;  // every carcass completed and no violation
  std::string end_state;
};

class SimCell {
 public:
  SimCell(const config::CellConfig& cfg, const SimRunOptions& opt);
  ~SimCell();
  SimCell(const SimCell&) = delete;
  SimCell& operator=(const SimCell&) = delete;

  SimRunResult run();

  // For tests and hooks.
  app::Cell& cell();
  app::Journal* journal();    // null without one
  mqtt::MqttSession* mqtt();  // null when [mqtt] is off or there is no journal
  [[nodiscard]] hal::Nanos now() const;
  [[nodiscard]] app::Phase phase() const;
  // The plant's robots, as the plant monitor sees them (the cycle timeline).
  [[nodiscard]] const sim::RobotSimulator& scan_robot() const;
  [[nodiscard]] const sim::RobotSimulator& cut_robot() const;
  void inject(const std::string& fault);
  bool measure_steps = false;

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
};

// Every fault `ovicut sim --fault` takes.
std::vector<std::string> sim_fault_names();
bool is_sim_fault(const std::string& name);
// The phase a fault is injected in by default (the one where it matters).
app::Phase default_fault_phase(const std::string& name);

}  // namespace ovicut::simulation
