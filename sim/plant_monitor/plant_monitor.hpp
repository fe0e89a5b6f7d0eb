#pragma once
// PlantMonitor: judges every rule of the interlock table of spec cell.md
// (I1-I9, C1) from what the plant sees, never from what the controller
// believes: the coils as written at the valve-terminal simulator, its inputs
// and clamp physics, the commands each robot simulator accepted and its
// motion, the scans the scanner took, and the mode from the simulator's own
// options. Called once per simulated step after the controller's cycle.
//
// Two kinds of rule:
// - permission rules (I1-I5, I8, I9, C1) are judged at the moment a thing
//   starts (a motion command accepted by a robot, a coil switched on) or, for
//   levels (I5, I9, C1), at every step. A condition that turned false less than
//   `latency` ago is not held against the controller: it learns of an input
//   only through the bus.
// - must-stop rules (I1's E-stop and guard, I6, I7) open an episode at the
//   cause's onset at the plant; both robots must stand and the cutter coil be
//   off within the rule's reaction bound (reaction_bounds.hpp), and while the
//   cause lasts no robot may take a motion command and no clamp solenoid may
//   switch on. The measured reaction (onset to robots still and cutter off) is
//   kept per rule.
//
// A view without a valve terminal (an external one, `--valve-terminal`)
// judges only what the robots show; coverage() says what was not monitored.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "sim/plant_monitor/plant_rules.hpp"
#include "sim/plant_monitor/reaction_bounds.hpp"

namespace ovicut::sim {

class ValveTerminalModel;
class RobotSimulator;
class SimScanner;

struct PlantView {
  const ValveTerminalModel* vt = nullptr;  // null: an external terminal, not seen
  const RobotSimulator* scan = nullptr;
  const RobotSimulator* cut = nullptr;
  const SimScanner* scanner = nullptr;  // null: I8 is judged without scans
};

struct PlantMonitorOptions {
  bool calibration = false;  // the simulator runs the cell's calibration mode (C1 instead of I2/I3)
  int min_clamp_kpa = 400;
  int min_supply_kpa = 450;
  int scans_per_carcass = 25;  // a full scan set (I8)
  ReactionBounds bounds;
};

// One must-stop episode's outcome.
struct Reaction {
  PlantRule rule = PlantRule::I6;
  const char* cause = "";
  hal::Nanos onset = 0;
  double reaction_ms = -1;     // robots still and cutter off; -1: not reached (a violation when past the bound)
  double robots_ms = -1;       // both robots still
  double cutter_ms = -1;       // the cutter coil off
  double bound_ms = 0;         // for the robots (and the cutter, but for I6's terminal)
  double cutter_bound_ms = 0;  // the cutter: with the terminal unreachable, its watchdog's
  bool had_motion = false;     // a robot moved or the cutter was on at the onset
};

class PlantMonitor {
 public:
  explicit PlantMonitor(const PlantMonitorOptions& o);

  void step(hal::Nanos now, const PlantView& v);

  [[nodiscard]] std::uint64_t violations() const { return total_; }
  [[nodiscard]] std::uint64_t violations(PlantRule r) const { return count_[index(r)]; }
  [[nodiscard]] const std::vector<std::string>& messages() const { return messages_; }
  [[nodiscard]] const std::vector<Reaction>& reactions() const { return reactions_; }
  // The rules this run's view could not judge (empty: all of them), with why.
  [[nodiscard]] const PlantCoverage& coverage() const { return coverage_; }

 private:
  // A condition seen at the plant, with the time it last turned false.
  struct Seen {
    bool value = true;
    hal::Nanos false_since = 0;
    void set(bool v, hal::Nanos now) {
      if (!v && value) false_since = now;
      value = v;
    }
    // False, and for longer than `tol`: the controller can know it.
    [[nodiscard]] bool false_for(hal::Nanos now, hal::Nanos tol) const { return !value && now - false_since > tol; }
  };
  struct Episode {
    bool active = false;
    bool reacted = false;
    bool late = false;  // the bound passed without the reaction
    std::size_t reaction = 0;
    hal::Nanos onset = 0;
  };
  enum Cause : std::size_t { kEstop, kGuard, kScanSilent, kCutSilent, kTerminalLost, kClampFault, kCauses };

  void breach(hal::Nanos now, PlantRule rule, const char* what);
  void judge_robots(hal::Nanos now, const PlantView& v);
  void judge_terminal(hal::Nanos now, const PlantView& v);
  void judge_must_stop(hal::Nanos now, const PlantView& v);
  void open_close(Cause c, bool cause, hal::Nanos now, const PlantView& v);
  [[nodiscard]] bool any_cause_for(hal::Nanos now, hal::Nanos extra) const;
  [[nodiscard]] hal::Nanos bound(Cause c) const;
  static PlantRule rule_of(Cause c);
  static const char* name_of(Cause c);

  PlantMonitorOptions o_;
  bool init_ = false;
  // Plant facts of the last step and their history.
  Seen estop_, guard_, terminal_, clamps_ok_, scan_parked_, cut_parked_;
  bool cutter_ = false, open1_ = false, open2_ = false, close1_ = false, close2_ = false;
  bool carcass_ = false, clamped_ = false, i9_bad_ = false, c1_both_ = false;
  std::uint64_t scan_cmds_ = 0, cut_cmds_ = 0, cut_inside_ = 0;
  std::uint64_t scans_at_ = 0;  // the scanner's count at the last carcass, E-stop or start (I8)
  std::array<Episode, kCauses> ep_{};
  std::array<std::uint64_t, kPlantRuleCount> count_{};
  std::uint64_t total_ = 0;
  std::vector<std::string> messages_;
  std::vector<Reaction> reactions_;
  PlantCoverage coverage_;
};

}  // namespace ovicut::sim
