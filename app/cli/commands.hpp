#pragma once
// The subcommands of spec interfaces.md. cli.cpp parses the options into these
// structs, loads the configuration and calls run_*; each run_* lives in its
// own cmd_<name>.cpp. A run_* returns an ExitCode and prints its own report;
// refused input is thrown as InputError (start-up code may throw).
#include <optional>
#include <string>

#include "config/cell_config.hpp"

namespace ovicut::cli {

struct CalibrateOptions {
  std::string samples;
  std::string out;
  std::string method = "robust";        // robust | paper
  std::string init = "identity";        // identity | closed-form (paper only)
  std::optional<double> noise_rot_deg;  // default: configuration priors
  std::optional<double> noise_mm;
  std::string svg;  // empty: none
};
int run_calibrate(const config::CellConfig& cfg, const CalibrateOptions& o);

struct PlanOptions {
  std::string scans;
  std::string calib;
  std::string out;
  std::string svg;
  std::string rapid;
};
int run_plan(const config::CellConfig& cfg, const PlanOptions& o);

struct SimOptions {
  int carcasses = 1;
  std::string fault;  // empty: none; "list": list the faults
  std::string report;
  std::string timeline;        // SVG timeline of one carcass cycle
  std::string valve_terminal;  // HOST:PORT of an external terminal
  bool realtime = false;
  bool calibrate = false;  // run the calibration mode first
  std::string out_dir = "ovicut-out";
  std::string hmi;  // HOST:PORT: the operator's web page (docs/hmi.md); implies realtime
};
int run_sim(const config::CellConfig& cfg, const SimOptions& o);

struct RunOptions {
  bool calibrate = false;  // the first Start runs the calibration mode (C1), then production
  std::string hmi;         // HOST:PORT instead of [hmi] listen
};
int run_run(const config::CellConfig& cfg, const RunOptions& o);

struct SimValveTerminalOptions {
  int port = 1502;
  std::string fault;
};
int run_sim_valve_terminal(const config::CellConfig& cfg, const SimValveTerminalOptions& o);

struct SimCameraOptions {
  std::string address = "127.0.0.1";  // a local interface's address
  std::string serial = "OVC3D01";
  std::string pixel_format = "Coord3D_ABC32f";
  int pose = 1;  // the scan pose it renders from (1-based)
};
int run_sim_camera(const config::CellConfig& cfg, const SimCameraOptions& o);

struct DesignScanOptions {
  std::string out;              // the [[scan.poses]] tables (TOML)
  int per_family = 6;           // envelope carcasses per shape family
  double max_spacing_mm = 6.0;  // the planner's density: largest point spacing on the surface
  int landmark_views = 1;       // poses that must see the neck end
  int hind_views = 1;           // poses that must see the hind legs' ends
  int tip_views = 2;            // poses that must see each foreleg tip
  int min_gain = 1;             // the greedy stops below this many target-views per pose
};
int run_design_scan(const config::CellConfig& cfg, const DesignScanOptions& o);

struct CtlOptions {
  std::string command;  // Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear
};
int run_ctl(const config::CellConfig& cfg, const CtlOptions& o);

struct StatusOptions {};
int run_status(const config::CellConfig& cfg, const StatusOptions& o);

}  // namespace ovicut::cli
