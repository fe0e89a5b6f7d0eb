#pragma once
// One loader per configuration section (loader.cpp calls them in file order).
// Each reads every key of its section, range-checks it and finishes the section
// so unknown keys are refused.
#include "config/cell_config.hpp"
#include "config/toml_section.hpp"

namespace ovicut::config::detail {

void load_valve_terminal(Section s, ValveTerminalConfig& out);
void load_robot_link(Section s, RobotLinkConfig& out);
void load_robot_model(Section s, RobotModelConfig& out);
void load_scan(Section s, ScanConfig& out, std::size_t max_scans);
void load_scanner(Section s, ScannerConfig& out);
void load_cutting(Section s, CuttingConfig& out);
void load_calibration(Section s, CalibrationConfig& out);
void load_cutter(Section s, CutterConfig& out);
void load_crop_boxes(Section& root, std::vector<CropBox>& out);
void load_carcass_id(Section s, CarcassIdConfig& out);
void load_capacity(Section s, CapacityConfig& out);
void load_timing(Section s, TimingConfig& out);
void load_safety(Section s, SafetyConfig& out);
void load_paths(Section s, PathsConfig& out);
void load_hmi(Section s, HmiConfig& out);
void load_mqtt(Section s, MqttConfig& out);
void load_sim(Section s, SimConfig& out);

// Joint vectors are written in degrees; the struct holds radians.
Joints joints_deg(Section& s, const char* key, double lo, double hi);

}  // namespace ovicut::config::detail
