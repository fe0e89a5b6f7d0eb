#pragma once
// RunPlant: the simulated plant of a real cell, for `ovicut run` end to end
// (tests/run_e2e). Everything speaks the cell's real transports on loopback,
// in real time, as the hardware would: the valve-terminal simulator as a
// Modbus TCP server, both robot simulators behind their own UDP CAN links
// (hal::UdpCanBus, docs/robot-link.md), and a scanner bridge (TCP,
// docs/scanner-link.md) that renders the carcass model from where the
// scanning robot really is. A plant thread steps the robots every
// millisecond, releases the carcass once its clamps open after a cycle, and
// runs the plant monitor of the HIL tests (sim/plant_monitor) over the plant
// itself.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config/cell_config.hpp"
#include "hal/clock.hpp"
#include "hal/linux/udp_can_bus.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/genicam_camera/genicam_camera_sim.hpp"
#include "sim/plant_monitor/plant_monitor.hpp"
#include "sim/robot/robot_simulator.hpp"
#include "sim/scanner/scanner_model.hpp"
#include "sim/scanner_bridge/scanner_bridge_server.hpp"
#include "sim/valve_terminal/valve_terminal_server.hpp"

namespace ovicut::test {

struct PlantSnapshot {
  std::uint64_t violations = 0;
  std::vector<std::string> messages;
  int cutter_starts = 0;       // cutter coil off -> on
  int carcasses_released = 0;  // clamps opened after a cycle, carcass gone
  bool scan_moving = false, cut_moving = false;
  bool cutter_on = false;
  double clamp1 = 0, clamp2 = 0;  // 0 open .. 1 closed
  std::uint64_t scans_served = 0;
  bool links_alive = false;  // both robots hear the controller's heartbeat
};

class RunPlant {
 public:
  // speed_scale: the robots move this much faster than their models.
  RunPlant(const config::CellConfig& cfg, double speed_scale, std::uint64_t carcass_seed);
  ~RunPlant();
  RunPlant(const RunPlant&) = delete;
  RunPlant& operator=(const RunPlant&) = delete;

  void start();  // throws std::runtime_error when a port cannot be bound
  void stop();

  [[nodiscard]] std::uint16_t valve_terminal_port() const { return vt_->port(); }
  [[nodiscard]] std::uint16_t scan_link_port() const { return scan_bus_.local_port(); }
  [[nodiscard]] std::uint16_t cut_link_port() const { return cut_bus_.local_port(); }
  [[nodiscard]] std::uint16_t scanner_port() const { return bridge_.port(); }
  // A GigE Vision 3D camera on 127.0.0.1 beside the bridge, rendering the
  // same way (sim/genicam_camera); throws std::runtime_error when it cannot run.
  void start_camera(const std::string& serial);
  [[nodiscard]] std::uint64_t camera_frames() const { return camera_ ? camera_->frames() : 0; }

  [[nodiscard]] PlantSnapshot snapshot();

 private:
  void run();
  void step(hal::Nanos now);
  void render(std::vector<cloud::Point>& out);

  const config::CellConfig& cfg_;
  hal::SystemClock clock_;
  std::unique_ptr<sim::ValveTerminalServer> vt_;
  hal::UdpCanBus scan_bus_{clock_}, cut_bus_{clock_};
  std::unique_ptr<sim::RobotSimulator> scan_robot_, cut_robot_;
  sim::ScannerBridgeServer bridge_;
  std::unique_ptr<sim::GenicamCameraSim> camera_;
  sim::ScannerModel scanner_;
  sim::CarcassModel carcass_;
  sim::PlantMonitor monitor_;

  std::mutex mu_;  // the robots, the monitor and the counters below
  PlantSnapshot snap_;
  bool was_clamped_ = false, carcass_on_hook_ = true;
  hal::Nanos opened_at_ = -1;
  std::uint64_t render_seed_ = 1;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace ovicut::test
