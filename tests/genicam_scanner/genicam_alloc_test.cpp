// The cycle's side of the GenICam scanner allocates nothing: trigger(),
// poll() and acknowledge() on the calling thread, while the driver's thread
// and Aravis's GLib threads receive and convert frames from the camera
// simulator on 127.0.0.1 into the caller's reserved cloud.
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>

#include "alloc_counter.hpp"
#include "drivers/genicam_scanner/genicam_scanner.hpp"
#include "hal/linux/aravis_camera.hpp"
#include "sim/genicam_camera/genicam_camera_sim.hpp"

using namespace ovicut;

TEST(GenicamAllocation, NoneOnTheCallingThread) {
  if (!test::AllocCounter::available()) GTEST_SKIP() << "malloc counting unavailable under sanitizers";
  sim::GenicamCameraOptions co;
  co.serial = "OVCALLOC";
  sim::GenicamCameraSim camera(co, [](std::uint64_t, std::vector<cloud::Point>& out) {
    for (int i = 0; i < 500; ++i)
      out.emplace_back(0.01f * static_cast<float>(i % 50), 0.01f * static_cast<float>(i / 50), 700.f);
  });
  std::string err;
  ASSERT_TRUE(camera.start(&err)) << err;
  hal::AravisCameraOptions ao;
  ao.address = co.interface;
  hal::AravisCamera aravis(ao);
  hal::SystemClock clock;
  drivers::GenicamScanner scanner(aravis, clock, drivers::GenicamScannerOptions{});
  ASSERT_TRUE(scanner.configure());
  scanner.start_thread();
  cloud::PointCloud cloud(co.width * co.height);
  auto scan = [&] {
    if (!scanner.trigger(cloud)) return hal::ScanState::Busy;
    hal::ScanState s = hal::ScanState::Busy;
    for (int i = 0; i < 5000 && (s = scanner.poll()) == hal::ScanState::Busy; ++i) {
      timespec ts{0, 1'000'000};
      nanosleep(&ts, nullptr);
    }
    scanner.acknowledge();
    return s;
  };
  ASSERT_EQ(scan(), hal::ScanState::Ready) << scanner.reason();  // connected, warm

  int ready = 0;
  test::AllocCounter::reset();
  test::AllocCounter::arm_this_thread();
  for (int i = 0; i < 4; ++i) ready += scan() == hal::ScanState::Ready ? 1 : 0;
  test::AllocCounter::disarm_this_thread();
  EXPECT_EQ(test::AllocCounter::allocations(), 0u);
  EXPECT_EQ(ready, 4);
  EXPECT_GT(cloud.size(), 0u);
  scanner.stop_thread();
}
