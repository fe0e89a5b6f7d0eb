#pragma once
// The cell configuration: one TOML file describes a cell; it is loaded once at
// start-up (config/loader.hpp) into this plain struct and handed to the layers.
// Nothing else reads the file. Units: mm, ms, kPa, degrees in the file;
// the loader converts angles to radians where a field says "rad".
//
// Each section's keys, types, ranges and defaults are documented in
// config/cell.example.toml, which is the reference for plant engineers.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/base/pose.hpp"
#include "algo/kinematics/opw_parameters.hpp"
#include "algo/plan/cutting_params.hpp"
#include "algo/plan/transit.hpp"

namespace ovicut::config {

// ---- valve terminal -------------------------------------------------------

enum class ModbusTransport { Tcp, Rtu };

// Addresses of every signal in the valve terminal's tables (interfaces.md,
// "default Modbus map"). A plant can remap every address.
struct ModbusMap {
  // coils
  std::uint16_t clamp1_close = 0, clamp1_open = 1, clamp2_close = 2, clamp2_open = 3, cutter_on = 4;
  // discrete inputs
  std::uint16_t clamp1_closed = 0, clamp1_opened = 1, clamp2_closed = 2, clamp2_opened = 3;
  std::uint16_t carcass_present = 4, estop_ok = 5, guard_ok = 6, cutter_running = 7;
  // input registers, kPa
  std::uint16_t supply_pressure = 0, clamp1_pressure = 1, clamp2_pressure = 2;
  // holding registers
  std::uint16_t heartbeat = 0;
};

struct ValveTerminalConfig {
  ModbusTransport transport = ModbusTransport::Tcp;
  std::string host = "127.0.0.1";            // TCP
  int port = 502;                            // TCP
  std::string serial_device = "/dev/ttyS0";  // RTU
  int baud = 115200;                         // RTU
  char parity = 'N';                         // RTU: N, E or O
  int data_bits = 8, stop_bits = 1;          // RTU
  int unit_id = 1;
  ModbusMap map;
  int pulse_ms = 200;            // solenoid pulse length
  int stroke_timeout_ms = 1500;  // from the start of the pulse to the limit switch
  int settle_ms = 1000;          // closed switch to minimum pressure
  int min_clamp_pressure_kpa = 400;
  int min_supply_pressure_kpa = 450;
  int response_timeout_ms = 50;  // per Modbus request
  int poll_period_ms = 10;       // I/O thread exchange period
  int heartbeat_period_ms = 50;  // holding register counter; the terminal's watchdog is 1 s
  int reconnect_min_ms = 100;    // bounded back-off
  int reconnect_max_ms = 2000;
  int stale_ms = 100;  // inputs older than this read as invalid (terminal lost)
};

// ---- robot links ------------------------------------------------------------

enum class LinkTransport { Can, Udp };

struct RobotLinkConfig {
  LinkTransport transport = LinkTransport::Can;
  std::string can_interface = "can0";     // transport can
  std::string udp_local = "127.0.0.1:0";  // transport udp: HOST:PORT
  std::string udp_remote = "127.0.0.1:0";
  int node_id = 1;  // 1..15, see docs/robot-link.md
  int heartbeat_period_ms = 100;
  int heartbeat_timeout_ms = 500;
  int ack_timeout_ms = 200;
  int command_retries = 2;
  int frame_base_id = 0x100;      // 11-bit CAN id base; ids base..base+0x7F (docs/robot-link.md)
  int path_frames_per_step = 32;  // path-download frames sent per control step
  int rx_frames_per_step = 256;   // frames read per control step at most
};

// ---- robots -------------------------------------------------------------------

struct RobotModelConfig {
  std::string model;          // e.g. "IRB 1600-10/1.45"
  OpwParameters opw;          // offsets in rad
  JointLimits limits;         // rad
  Joints joint_speed{};       // rad/s, for motion-time estimates in the simulator
  Joints joint_accel{};       // rad/s^2: the simulator's trapezoidal joint moves (docs/cell.md)
  Joints park{};              // rad: the park joint position, in the safe zone
  double speed_mm_s = 250;    // Cartesian speed for cut paths (RAPID speeddata)
  double accel_mm_s2 = 1000;  // Cartesian acceleration along paths (and through zones)
  int zone_mm = 1;            // RAPID zonedata between waypoints
};

// Transits (cutter off, outside the carcass's grown box) run at this many
// times the cut speed, their via-points blended with the via zone (the
// planner keeps every via that far from the grown box, algo/plan/transit.hpp)
// and the approach and retract with the end zone: the RAPID program's
// vTransit, zVia and z10 (app/planning/plan_rapid.cpp); the robot simulator
// runs the transit paths (even path ids) the same way.
inline constexpr double kTransitSpeedFactor = 4.0;
inline constexpr int kTransitViaZoneMm = plan::kTransitViaZoneMm;
inline constexpr int kTransitZoneMm = plan::kTransitEndZoneMm;

// ---- scanning -----------------------------------------------------------------

struct ScanPose {
  int area = 0;   // 1..areas, top to bottom
  int index = 0;  // 1..per area
  Pose flange;    // A: {O1}->{E1}, commanded
};

struct ScanConfig {
  double hold_s = 2.0;          // standstill per pose (the paper: 2 s)
  std::vector<ScanPose> poses;  // the paper: 25 = 5 areas x 5 scans
};

// How ovicut reaches the scanner: the scanner link to the bridge on the
// scanner PC (docs/scanner-link.md), or none (every scan fails; `ovicut sim`
// uses its simulated scanner whatever this says).
// Or a GenICam 3D camera over GigE Vision (transport = "genicam",
// docs/scanner-link.md "GenICam cameras"): address is then the camera's IPv4
// address, or "" with serial set.
enum class ScannerTransport { None, Tcp, Genicam };

struct ScannerConfig {
  ScannerTransport transport = ScannerTransport::None;
  std::string address = "127.0.0.1:47300";  // HOST:PORT of the bridge
  std::string host = "127.0.0.1";           // address split by the loader
  int port = 47300;
  std::string serial;                // genicam: DeviceSerialNumber (or "" and address)
  double exposure_us = 0;            // genicam: ExposureTime; 0: as the camera is
  std::string pixel_format;          // genicam: "Coord3D_ABC32f", "Coord3D_C16", or "" (as the camera is)
  int frame_retries = 2;             // genicam: an incomplete frame is triggered again this often
  double working_distance_mm = 640;  // best focus (the paper)
  double range_min_mm = 400, range_max_mm = 900;
  double fov_h_deg = 60, fov_v_deg = 45;
  int trigger_timeout_ms = 3000;
};

// ---- cutting scheme ---------------------------------------------------------------

// The [cutting] section is the planner's own parameter type: one
// definition, no copy to drift (algo/plan/cutting_params.hpp).
using StartSide = plan::StartSide;
using CuttingConfig = plan::CuttingParams;

// ---- calibration ----------------------------------------------------------------

struct CalibrationConfig {
  std::string file = "calib.json";
  std::string method = "robust";  // robust | paper
  double noise_rot_deg = 0.05;    // pose-noise priors, per axis
  double noise_mm = 0.1;
  int max_age_days = 30;
  double max_residual_rot_deg = 0.5;  // validity limits on the rms residuals
  double max_residual_mm = 2.0;
  // the paper method's parameters (seed 2.2)
  std::array<double, 4> mu{1, 1, 1, 1};
  int svrg_m = 3;
  double eta0 = 0.1;
  int max_iterations = 5000;
  double tolerance = 1e-10;
  // calibration mode in the cell: where both robots go
  std::vector<Joints> scan_robot_poses;  // rad
  std::vector<Joints> cut_robot_poses;   // rad
};

// ---- cutter -----------------------------------------------------------------------

struct CutterConfig {
  Pose tool;  // {U} in {E2}
  double steriliser_dwell_s = 8.0;
  int spin_up_ms = 300;  // cutter running input expected within this
};

// ---- fixture, carcass id, capacities, timing -----------------------------------------

struct CropBox {
  std::string name;
  Vec3 min = Vec3::Zero();  // {O2}, mm
  Vec3 max = Vec3::Zero();
};

enum class CarcassIdSource { Counter, Register };

struct CarcassIdConfig {
  CarcassIdSource source = CarcassIdSource::Counter;
  std::uint16_t register_address = 1;  // holding register the line writes (source = register)
  int first = 1;                       // first counter value
};

struct CapacityConfig {
  int max_points_per_scan = 300000;
  int max_scans = 32;
  int max_calibration_samples = 512;
  int max_waypoints_per_cut = 400;
};

struct TimingConfig {
  int control_period_ms = 4;
};

struct SafetyConfig {
  int debounce_ms = 20;
};

struct PathsConfig {
  std::string journal = "ovicut.journal";
  std::string status = "ovicut.status";
  std::string control_socket = "ovicut.sock";
  std::string output_dir = "ovicut-out";
};

// ---- operator's web page -------------------------------------------------------------
// [hmi] (docs/hmi.md): optional; no section, or an empty listen, turns it off.

struct HmiConfig {
  std::string listen;      // "HOST:PORT" (IPv4 literal, or [::1]); "" : no HMI
  std::string token_file;  // one line, the bearer token; mode 0600/0400; "" : none (loopback only)
};

// The listen address is an IPv4 literal (or "[::1]") with a port 1..65535.
// False with what is wrong in *why.
bool parse_hmi_listen(const std::string& listen, std::string* host, int* port, std::string* why);
// 127.0.0.0/8 or [::1].
bool hmi_listen_is_loopback(const std::string& listen);

// ---- plant data over MQTT ----------------------------------------------------------
// [mqtt] (docs/mqtt.md): optional; no section, or no broker, turns it off.

struct MqttConfig {
  std::string broker;                  // "HOST:PORT"; "" : no publisher
  std::string client_id;               // "" : "ovicut-{site}-{area}-{line}-{cell}"
  std::string site, area, line, cell;  // ISA-95 names: the topic prefix site/area/line/cell/
  std::string username;
  std::string password_file;        // one line; mode 0600/0400; "" : none
  std::string ca_file;              // TLS: the broker's CA; "" : no TLS
  std::string cert_file, key_file;  // TLS client certificate and its key; "" : none
  int keepalive_s = 30;
  int protocol = 4;                // MQTT 3.1.1 (4) or 5 (5); the file says "3.1.1" or "5"
  int outbox_max_records = 10000;  // alarms and cycle records kept on disk until PUBACK
};

// ---- simulator ------------------------------------------------------------------------
// The true geometry and the models' parameters of `ovicut sim`; a real cell's
// file keeps the section (the loader wants every key) and it is ignored by `run`.

struct SimConfig {
  std::uint64_t seed = 1;
  Pose true_X;                              // {E1}->{S}: scanner on the scanning robot's flange
  Pose true_Y;                              // {O1}->{O2}: base to base
  Pose true_Z;                              // {E2}->{T}: calibration target on the cutting robot's flange
  double scanner_noise_mm = 0.2;            // per point, along the ray
  double stray_fraction = 0.002;            // points floating in front of the surface
  double hole_fraction = 0.01;              // points dropped in patches
  double point_spacing_mm = 2.0;            // scanner sampling on the carcass surface
  double scanner_max_incidence_deg = 80.0;  // surfaces seen more obliquely than this return no point
  double time_scale = 50.0;                 // simulated seconds per wall second without --realtime
  int calibration_samples = 30;
  double robot_speed_deg_s = 90;  // joint speed of the simulated robots
};

// ---- the whole cell -----------------------------------------------------------------

struct CellConfig {
  std::string source;  // file name it was read from, for messages
  std::string name = "cell";
  ValveTerminalConfig valve_terminal;
  RobotLinkConfig scan_link;
  RobotLinkConfig cut_link;
  RobotModelConfig scan_robot;
  RobotModelConfig cut_robot;
  ScanConfig scan;
  ScannerConfig scanner;
  CuttingConfig cutting;
  CalibrationConfig calibration;
  CutterConfig cutter;
  std::vector<CropBox> crop_boxes;
  CarcassIdConfig carcass_id;
  CapacityConfig capacity;
  TimingConfig timing;
  SafetyConfig safety;
  PathsConfig paths;
  HmiConfig hmi;
  MqttConfig mqtt;
  SimConfig sim;
};

}  // namespace ovicut::config
