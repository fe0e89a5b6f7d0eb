#pragma once
// PlanService: merging and planning off the control cycle's thread. The cycle
// submits a job (the scans, their flange poses and the calibration), polls
// without blocking, and reads the result when it is Done. The implementation
// reserves all its memory at start-up (app/planning/plan_worker.hpp);
// tests may substitute their own.
#include <cstdint>
#include <span>

#include "algo/base/pose.hpp"
#include "algo/cloud/point_cloud.hpp"
#include "drivers/robot_link/robot_link.hpp"

namespace ovicut::app {

struct PlanJob {
  std::span<const cloud::PointCloud> scans;  // in {S}; alive and untouched until Done/Failed
  std::span<const Pose> flange;              // A_i, reported at standstill
  Pose X, Y;                                 // calibration
  std::uint32_t carcass_id = 0;
};

enum class PlanStatus : std::uint8_t { Idle, Busy, Done, Failed };

struct PlanSummary {
  double z_neck = 0, z_foreleg = 0, z_hindleg = 0;
  std::uint64_t points_in = 0, points_used = 0;
  double plan_time_ms = 0;
  int cuts = 0;
};

class PlanService {
 public:
  virtual ~PlanService() = default;
  virtual bool submit(const PlanJob& job) = 0;  // false when busy
  virtual PlanStatus poll() = 0;
  virtual void acknowledge() = 0;  // back to Idle after Done/Failed
  // Valid while Done, until acknowledge(): cuts in run order (cfg cutting.order).
  [[nodiscard]] virtual int cut_count() const = 0;
  [[nodiscard]] virtual int cut_id(int i) const = 0;
  // From park or the previous retract to this cut's approach (approach last).
  [[nodiscard]] virtual std::span<const drivers::PathPoint> transit(int i) const = 0;
  // Approach, the tool targets of the waypoints, retract.
  [[nodiscard]] virtual std::span<const drivers::PathPoint> path(int i) const = 0;
  [[nodiscard]] virtual const PlanSummary& summary() const = 0;
  [[nodiscard]] virtual const char* error() const = 0;  // when Failed
};

}  // namespace ovicut::app
