#pragma once
// CycleTiming: where a carcass's time goes. Sampled after every simulated
// step (SimRunOptions::on_step), it keeps runs of equal state in five lanes:
// the cell's cycle phase (app/cell/phases.hpp, the critical path), the
// scanning robot and the cutting robot as the plant sees them (moving,
// holding for a scan, on a path, dwelling in the steriliser), the clamps
// and the cutter's running signal. From those: each carcass's phase times
// (clamp, each scan's move/hold/acquire, plan ready, each cut's transit,
// spin-up, run and spin-down, park, sterilise, unclamp), the carcasses per
// hour, and an SVG timeline of one carcass cycle for a plant engineer.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cell/phases.hpp"

namespace ovicut::simulation {

class SimCell;

enum class Lane : std::uint8_t { Phase, ScanRobot, CutRobot, Clamps, Cutter };
inline constexpr int kLaneCount = 5;

// What a lane is doing (0 in every lane: idle / open / off, not drawn).
enum class Activity : std::uint8_t {
  Idle = 0,
  JointMove,    // a robot on a joint move (scan pose, park, approach)
  ScanHold,     // the scanning robot standing for a scan (hold and capture)
  Transit,      // the cutting robot on a transit path (cutter off)
  Cutting,      // the cutting robot on a cut path
  Retract,      // the cutting robot leaving a stopped cut
  Sterilise,    // the cutting robot's blade in the steriliser
  ClampMoving,  // clamps neither all open nor all closed
  Clamped,      // both clamps closed
  CutterOn,     // the cutter's running signal
};
const char* to_string(Activity a);

struct TimeSegment {
  Lane lane = Lane::Phase;
  std::uint8_t code = 0;      // app::Phase for the phase lane, Activity otherwise
  std::uint32_t carcass = 0;  // the cell's carcass id when the segment began
  int index = -1;             // scan pose or cut id (phase lane)
  double t0 = 0, t1 = 0;      // s since the run's start
};

class CycleTiming {
 public:
  CycleTiming();
  void sample(SimCell& sim);  // after every step
  void finish(double t_s);    // closes the open segments

  [[nodiscard]] const std::vector<TimeSegment>& segments() const { return segments_; }
  // Per carcass: the phase breakdown, and over the run the carcasses per hour
  // (completed carcasses over the time from the first one's start to the
  // last one's end; the hook's 2 s between carcasses included).
  [[nodiscard]] nlohmann::json report() const;
  // One line per phase group, means over the completed carcasses.
  [[nodiscard]] std::string summary() const;
  // The SVG timeline of one carcass (the second when there are two or more:
  // its cycle shows the overlap with the one before and after).
  [[nodiscard]] std::string timeline_svg(std::uint32_t carcass = 0) const;

 private:
  struct Open {
    std::uint8_t code = 0;
    std::uint32_t carcass = 0;
    int index = -1;
    double t0 = 0;
    bool active = false;
  };
  void update(Lane lane, std::uint8_t code, std::uint32_t carcass, int index, double t);
  std::vector<TimeSegment> segments_;
  Open open_[kLaneCount];
  std::uint64_t last_dwell_ns_ = 0;
  double t_ = 0;
};

}  // namespace ovicut::simulation
