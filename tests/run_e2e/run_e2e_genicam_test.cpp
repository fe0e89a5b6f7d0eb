// `ovicut run` end to end with [scanner] transport = "genicam": the same
// plant as run_e2e_test (run_plant.hpp), but the scans come from a GigE
// Vision 3D camera on 127.0.0.1 (sim/genicam_camera, Aravis's GVCP/GVSP
// stack) in Coord3D_C16, rendering the carcass from where the scanning robot
// simulator really is, through the controller's GenICam driver into a plan.
#include <gtest/gtest.h>

#include <cstring>

#include "run_plant.hpp"
#include "run_rig.hpp"

using namespace ovicut;
using namespace std::chrono_literals;

namespace {

TEST(RunE2EGenicam, OneCarcassScannedThroughGigEVision) {
  const auto dir = std::filesystem::temp_directory_path() / ("ovicut-run-e2e-genicam-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto sim_cfg = test::with_loaded_runner_timing(config::load_embedded_sim());
  test::RunPlant plant(sim_cfg, 4.0, 11);
  plant.start();
  plant.start_camera("OVCE2E01");
  const test::RunRigPorts ports{plant.valve_terminal_port(), plant.scan_link_port(), plant.cut_link_port(),
                                plant.scanner_port()};
  std::string text = test::run_config_text(dir.string(), ports);
  text = test::set_key(text, "scanner", "transport", test::quoted("genicam"));
  text = test::set_key(text, "scanner", "address", test::quoted(""));
  const auto at = text.find("[scanner]\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 10, "serial = \"OVCE2E01\"\nexposure_us = 5000\npixel_format = \"Coord3D_C16\"\n");
  const std::string config = (dir / "cell.toml").string();
  std::ofstream(config) << text;
  const auto cfg = config::load_file(config);
  ASSERT_EQ(cfg.scanner.transport, config::ScannerTransport::Genicam);
  test::write_true_calibration(cfg, cfg.calibration.file, 1.0);
  const std::string run_log = (dir / "run.log").string(), ctl_log = (dir / "ctl.log").string();
  auto ctl = [&](const std::string& c) { return test::ovicut_exit({"ctl", "--config", config, c}, ctl_log); };
  auto status = [&] { return test::read_status(cfg.paths.status); };
  test::RunProcess run(config, run_log);
  ASSERT_TRUE(test::wait_for([&] { return ctl("status") == 0; }, 10s)) << test::file_text(run_log);
  ASSERT_EQ(ctl("Reset"), 0);
  ASSERT_TRUE(test::wait_for(
      [&] {
        auto s = status();
        return s && std::strcmp(s->state, "Idle") == 0;
      },
      30s))
      << "status: " << test::file_text(cfg.paths.status);
  ASSERT_EQ(ctl("Start"), 0);
  ASSERT_TRUE(test::wait_for(
      [&] {
        auto s = status();
        return s && (s->carcasses_completed >= 1 || s->carcasses_aborted >= 1);
      },
      240s))
      << "status: " << test::file_text(cfg.paths.status) << "\nrun log:\n"
      << test::file_text(run_log) << "\njournal's end:\n"
      << test::file_tail(cfg.paths.journal, 60);
  const auto s = *status();
  EXPECT_EQ(s.carcasses_completed, 1u) << test::file_text(run_log);
  EXPECT_EQ(s.cuts_done, 7u);
  const auto code = run.signal_and_wait(SIGTERM, 20s);
  ASSERT_TRUE(code.has_value()) << "ovicut run did not stop on SIGTERM";
  EXPECT_EQ(*code, 0) << test::file_text(run_log);
  const auto p = plant.snapshot();
  EXPECT_EQ(p.violations, 0u) << (p.messages.empty() ? "" : p.messages.front());
  EXPECT_EQ(p.scans_served, 0u);  // nothing through the TCP bridge
  EXPECT_GE(plant.camera_frames(), cfg.scan.poses.size());
  EXPECT_TRUE(std::filesystem::exists(cfg.paths.output_dir + "/carcass-1.plan.json"));
  plant.stop();
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
