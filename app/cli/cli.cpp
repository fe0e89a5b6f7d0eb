#include "app/cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "config/loader.hpp"

namespace ovicut::cli {
namespace {

// The cell's commands, and `status` (the controller's status line as JSON, docs/services.md).
constexpr std::array<std::string_view, 10> kCtlCommands = {"Reset",   "Start",     "Stop",  "Hold",  "Unhold",
                                                           "Suspend", "Unsuspend", "Abort", "Clear", "status"};

// A subcommand with the --config option every command takes.
CLI::App* add_command(CLI::App& app, const char* name, const char* what, std::string& config_path) {
  CLI::App* c = app.add_subcommand(name, what);
  c->add_option("--config", config_path, "cell configuration file (TOML)")->type_name("FILE");
  return c;
}

config::CellConfig load_config(const std::string& path, bool required, const char* cmd) {
  if (!path.empty()) return config::load_file(path);
  if (required) throw InputError(std::string("ovicut ") + cmd + ": --config FILE is required");
  return config::load_embedded_sim();
}

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"ovicut: cell controller of a sheep-carcass cutting cell", "ovicut"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", "ovicut 0.1.0");
  std::string config_path;

  CalibrateOptions cal;
  CLI::App* c_cal = add_command(app, "calibrate", "solve AXB = YCZ from a sample file", config_path);
  c_cal->add_option("--samples", cal.samples, "calibration sample file")->required()->type_name("FILE");
  c_cal->add_option("--out", cal.out, "calibration result (calib.json)")->required()->type_name("FILE");
  c_cal->add_option("--method", cal.method, "solver")->check(CLI::IsMember({"robust", "paper"}))->capture_default_str();
  c_cal->add_option("--init", cal.init, "start of the paper method")
      ->check(CLI::IsMember({"identity", "closed-form"}))
      ->capture_default_str();
  c_cal
      ->add_option("--noise-rot-deg", cal.noise_rot_deg,
                   "std of each measured pose's rotation, deg per axis (default: configuration)")
      ->check(CLI::Range(0.0, 10.0))
      ->type_name("R");
  c_cal
      ->add_option("--noise-mm", cal.noise_mm,
                   "std of each measured pose's translation, mm per axis (default: configuration)")
      ->check(CLI::Range(0.0, 100.0))
      ->type_name("T");
  c_cal->add_option("--svg", cal.svg, "draw the per-sample residuals")->type_name("FILE");

  PlanOptions plan;
  CLI::App* c_plan = add_command(app, "plan", "merge one carcass's scans and plan the seven cuts", config_path);
  c_plan->add_option("--scans", plan.scans, "scan folder (poses.csv and the clouds)")->required()->type_name("DIR");
  c_plan->add_option("--calib", plan.calib, "calibration result (calib.json)")->required()->type_name("FILE");
  c_plan->add_option("--out", plan.out, "cut plan (plan.json)")->required()->type_name("FILE");
  c_plan->add_option("--svg", plan.svg, "picture of the plan")->type_name("FILE");
  c_plan->add_option("--rapid", plan.rapid, "ABB RAPID module of the cut paths")->type_name("FILE");

  SimOptions sim;
  CLI::App* c_sim = add_command(app, "sim", "run the whole cell on simulated hardware", config_path);
  c_sim->add_option("--carcasses", sim.carcasses, "carcasses to process")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  c_sim->add_option("--fault", sim.fault, "inject a simulator fault ('list' lists them)")->type_name("NAME");
  c_sim->add_option("--report", sim.report, "write the simulation report (JSON)")->type_name("FILE");
  c_sim->add_option("--timeline", sim.timeline, "write an SVG timeline of one carcass cycle")->type_name("FILE");
  c_sim->add_option("--valve-terminal", sim.valve_terminal, "use an external Modbus TCP valve terminal")
      ->type_name("HOST:PORT");
  c_sim->add_flag("--realtime", sim.realtime, "run simulated time at wall-clock speed");
  c_sim->add_flag("--calibrate", sim.calibrate, "run the calibration mode before production");
  c_sim->add_option("--hmi", sim.hmi, "serve the operator's web page (implies --realtime; the HMI is the operator)")
      ->type_name("HOST:PORT");
  c_sim->add_option("--out", sim.out_dir, "folder for each carcass's plan (JSON, SVG, RAPID)")
      ->type_name("DIR")
      ->capture_default_str();

  RunOptions run_opts;
  CLI::App* c_run = add_command(app, "run", "run the real cell", config_path);
  c_run->add_flag("--calibrate", run_opts.calibrate,
                  "the first Start runs the calibration mode (no carcass on the hook, cutter off), saves "
                  "[calibration] file, then the cell cuts with it");
  c_run->add_option("--hmi", run_opts.hmi, "serve the operator's web page here instead of [hmi] listen")
      ->type_name("HOST:PORT");

  SimValveTerminalOptions vt;
  CLI::App* c_vt = add_command(app, "sim-valve-terminal",
                               "the valve-terminal simulator alone (Modbus TCP on 127.0.0.1)", config_path);
  c_vt->add_option("--port", vt.port, "TCP port on 127.0.0.1")->required()->check(CLI::Range(0, 65535));
  c_vt->add_option("--fault", vt.fault, "inject a fault")->type_name("NAME");

  SimCameraOptions cam;
  CLI::App* c_cam =
      add_command(app, "sim-camera", "the GigE Vision 3D camera simulator alone (Aravis, loopback)", config_path);
  c_cam->add_option("--address", cam.address, "a local interface's IPv4 address (127.0.0.1)")->required();
  c_cam->add_option("--serial", cam.serial, "the camera's serial number")->required();
  c_cam->add_option("--pixel-format", cam.pixel_format, "Coord3D_ABC32f or Coord3D_C16 until a client sets it");
  c_cam->add_option("--pose", cam.pose, "render from this scan pose (1-based)");

  DesignScanOptions ds;
  CLI::App* c_ds =
      add_command(app, "design-scan",
                  "choose the fewest scan poses that cover what the plan needs (simulated carcasses)", config_path);
  c_ds->add_option("--out", ds.out, "write the [[scan.poses]] tables here (TOML)")->required()->type_name("FILE");
  c_ds->add_option("--carcasses-per-family", ds.per_family, "envelope carcasses per shape family (1..12)")
      ->capture_default_str();
  c_ds->add_option("--max-spacing-mm", ds.max_spacing_mm, "largest point spacing on the surface a view counts at")
      ->capture_default_str();
  c_ds->add_option("--landmark-views", ds.landmark_views, "poses that must see the neck end (1..4)")
      ->capture_default_str();
  c_ds->add_option("--hind-views", ds.hind_views, "poses that must see the hind legs' ends (1..4)")
      ->capture_default_str();
  c_ds->add_option("--tip-views", ds.tip_views, "poses that must see each foreleg tip (1..4)")->capture_default_str();
  c_ds->add_option("--min-gain", ds.min_gain, "stop when the next pose adds fewer target-views (1: a full cover)")
      ->capture_default_str();

  CtlOptions ctl;
  CLI::App* c_ctl = add_command(app, "ctl", "send a command to the running controller", config_path);
  c_ctl
      ->add_option("COMMAND", ctl.command,
                   "Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear, or status (the status as JSON)")
      ->required();

  StatusOptions status;
  CLI::App* c_status = add_command(app, "status", "print the running controller's state", config_path);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string where = "ovicut";
    for (const auto* sc : app.get_subcommands()) where += " " + sc->get_name();
    std::cerr << where << ": " << e.what() << " (try --help)\n";
    return kExitBadInput;
  }

  try {
    if (c_cal->parsed()) return run_calibrate(load_config(config_path, false, "calibrate"), cal);
    if (c_plan->parsed()) return run_plan(load_config(config_path, false, "plan"), plan);
    if (c_sim->parsed()) return run_sim(load_config(config_path, false, "sim"), sim);
    if (c_run->parsed()) return run_run(load_config(config_path, true, "run"), run_opts);
    if (c_vt->parsed()) return run_sim_valve_terminal(load_config(config_path, false, "sim-valve-terminal"), vt);
    if (c_cam->parsed()) return run_sim_camera(load_config(config_path, false, "sim-camera"), cam);
    if (c_ds->parsed()) return run_design_scan(load_config(config_path, false, "design-scan"), ds);
    if (c_ctl->parsed()) {
      bool known = false;
      for (const auto& k : kCtlCommands) {
        if (CLI::detail::to_lower(std::string(k)) == CLI::detail::to_lower(ctl.command)) {
          ctl.command = k;
          known = true;
        }
      }
      if (!known) {
        std::cerr << "ovicut ctl: unknown command \"" << ctl.command
                  << "\" (expected Reset, Start, Stop, Hold, Unhold, Suspend, Unsuspend, Abort, Clear or status)\n";
        return kExitBadInput;
      }
      return run_ctl(load_config(config_path, false, "ctl"), ctl);
    }
    if (c_status->parsed()) return run_status(load_config(config_path, false, "status"), status);
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const EnvironmentError& e) {
    std::cerr << e.what() << "\n";
    return kExitEnvironment;
  } catch (const std::exception& e) {
    std::cerr << "ovicut: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitBadInput;
}

}  // namespace ovicut::cli
