// `ovicut sim-camera --address A --serial S [--pose N]`: the GigE Vision 3D
// camera simulator alone (sim/genicam_camera), on the local address A
// (127.0.0.1 on a plain loopback), until SIGINT or SIGTERM. It renders the
// configuration's simulated carcass as the scanner sees it from scan pose N
// (1-based, default 1) with the true X and Y of [sim]: standing alone it has
// no robot simulator to say where the scanner is (the end-to-end harness
// gives it the scanning robot's true pose instead). Prints one line on
// stdout once the camera answers. Exit: 0 after a signal, 2 for bad options,
// 4 when the camera cannot run (no such local address, GVCP port taken).

#include <cstdio>
#include <string>

#include "app/cli/stop_signals.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "sim/carcass/carcass_model.hpp"
#include "sim/genicam_camera/genicam_camera_sim.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace ovicut::cli {

int run_sim_camera(const config::CellConfig& cfg, const SimCameraOptions& o) {
  if (o.serial.empty() || o.serial.size() > 15) {
    std::fprintf(stderr, "sim-camera: --serial: '%s' must be 1..15 characters\n", o.serial.c_str());
    return kExitBadInput;
  }
  if (o.pose < 1 || static_cast<std::size_t>(o.pose) > cfg.scan.poses.size()) {
    std::fprintf(stderr, "sim-camera: --pose: %d is outside 1..%zu (the configured scan poses)\n", o.pose,
                 cfg.scan.poses.size());
    return kExitBadInput;
  }
  std::uint32_t pixel_format = 0x026000C0u;
  if (o.pixel_format == "Coord3D_C16") {
    pixel_format = 0x011000B8u;
  } else if (o.pixel_format != "Coord3D_ABC32f") {
    std::fprintf(stderr, "sim-camera: --pixel-format: '%s' is not Coord3D_ABC32f or Coord3D_C16\n",
                 o.pixel_format.c_str());
    return kExitBadInput;
  }
  const StopSignals stop;  // before the server's threads exist (stop_signals.hpp)

  const sim::ScannerModel model(cfg.scanner, cfg.sim);
  const sim::CarcassModel carcass = sim::CarcassModel::random(cfg.sim.seed);
  const Pose T_O2_S =
      cfg.sim.true_Y.inverse() * cfg.scan.poses[static_cast<std::size_t>(o.pose - 1)].flange * cfg.sim.true_X;
  cloud::PointCloud scratch(static_cast<std::size_t>(cfg.capacity.max_points_per_scan));
  auto opts = sim::camera_options_for(cfg.scanner, cfg.sim);
  opts.interface = o.address;
  opts.serial = o.serial;
  opts.pixel_format = pixel_format;
  int rc = kExitOk;
  {
    sim::GenicamCameraSim camera(opts, [&](std::uint64_t frame, std::vector<cloud::Point>& out) {
      (void)model.render(carcass, T_O2_S, cfg.sim.seed + frame, scratch);
      out.assign(scratch.points().begin(), scratch.points().end());
    });
    std::string err;
    if (!camera.start(&err)) {
      std::fprintf(stderr, "sim-camera: %s\n", err.c_str());
      rc = kExitEnvironment;
    } else {
      std::printf("sim-camera: GigE Vision camera %s on %s (%ux%u, scan pose %d)\n", o.serial.c_str(),
                  o.address.c_str(), opts.width, opts.height, o.pose);
      std::fflush(stdout);
      stop.wait();
      camera.stop();
    }
  }
  return rc;
}

}  // namespace ovicut::cli
