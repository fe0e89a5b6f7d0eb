// The GenICam scanner's state machine stepped by hand (ManualClock) over a
// scripted camera: no network, no sleeps. The loopback tests run the same
// driver through Aravis.
#include "drivers/genicam_scanner/genicam_scanner.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <deque>
#include <vector>

namespace ovicut {
namespace {

constexpr std::uint32_t kAbc = 0x026000C0u;

class ScriptedCamera final : public hal::Camera3d {
 public:
  bool open_ok = true;
  hal::CameraFault open_fault = hal::CameraFault::NotFound;
  bool frame_on_trigger = true;
  hal::CameraFault frame_fault = hal::CameraFault::None;
  int faulty_frames = -1;  // frames that get frame_fault before good ones come; -1: all
  std::atomic<bool> lost_flag{false};
  int opens = 0, closes = 0, triggers = 0;
  std::vector<std::byte> frame = std::vector<std::byte>(12 * 4);  // 2 x 2 ABC32f
  std::uint32_t width = 2, height = 2;

  ScriptedCamera() {
    const float pts[12] = {1, 2, 700, 3, 4, 700, 0, 0, 0, 5, 6, 700};  // one invalid (C = 0)
    std::memcpy(frame.data(), pts, sizeof pts);
  }
  hal::ManualClock* clock = nullptr;  // open() takes open_ms of it
  int open_ms = 0;

  Expected<scan3d::Scan3dParams, hal::CameraFault> open() override {
    ++opens;
    if (clock != nullptr) clock->advance(hal::ms_to_ns(open_ms));
    if (!open_ok) {
      std::strcpy(detail_, "no camera with serial X (found: none)");
      return unexpected(open_fault);
    }
    is_open_ = true;
    lost_flag = false;
    scan3d::Scan3dParams p;
    p.invalid_flag = true;
    return p;
  }
  void close() override {
    if (is_open_) ++closes;
    is_open_ = false;
    pending_ = false;
  }
  [[nodiscard]] bool is_open() const override { return is_open_; }
  hal::CameraFault trigger() override {
    ++triggers;
    pending_ = frame_on_trigger || faulting();
    return hal::CameraFault::None;
  }
  hal::CameraFault wait_frame(hal::Nanos, scan3d::FrameView& out, bool& got) override {
    got = false;
    if (!pending_) return hal::CameraFault::None;
    pending_ = false;
    if (faulting()) {
      if (faulty_frames > 0) --faulty_frames;
      std::strcpy(detail_, "missing packets after resend requests");
      return frame_fault;
    }
    out = {kAbc, width, height, frame.data(), frame.size()};
    got = true;
    return hal::CameraFault::None;
  }
  void release_frame() override {}
  [[nodiscard]] bool lost() const override { return lost_flag.load(); }
  [[nodiscard]] hal::CameraCounters counters() const override { return {}; }
  [[nodiscard]] const char* detail() const override { return detail_; }

 private:
  [[nodiscard]] bool faulting() const { return frame_fault != hal::CameraFault::None && faulty_frames != 0; }
  bool is_open_ = false, pending_ = false;
  char detail_[128] = "";
};

struct Machine {
  ScriptedCamera cam;
  hal::ManualClock clock{1'000'000'000};
  drivers::GenicamScannerOptions opt;
  std::unique_ptr<drivers::GenicamScanner> s;
  cloud::PointCloud cloud{16};

  explicit Machine(int frame_retries = 2) {
    opt.frame_retries = frame_retries;
    opt.frame_timeout = hal::ms_to_ns(1000);
    opt.reconnect_min = hal::ms_to_ns(100);
    opt.reconnect_max = hal::ms_to_ns(400);
    s = std::make_unique<drivers::GenicamScanner>(cam, clock, opt);
    EXPECT_TRUE(s->configure());
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      s->step(clock.now());
      clock.advance(hal::ms_to_ns(1));
    }
  }
  // Steps until the scan is no longer Busy (at most `ms` of simulated time).
  hal::ScanState finish(int ms = 5000) {
    for (int i = 0; i < ms && s->poll() == hal::ScanState::Busy; ++i) run_ms(1);
    return s->poll();
  }
};

TEST(GenicamScanner, ConstructsWithoutIoAndRefusesBadOptions) {
  ScriptedCamera cam;
  hal::ManualClock clock;
  drivers::GenicamScannerOptions o;
  o.reconnect_max = o.reconnect_min - 1;
  drivers::GenicamScanner s(cam, clock, o);
  EXPECT_EQ(cam.opens, 0);
  EXPECT_FALSE(s.configure());
  o = {};
  o.frame_timeout = 0;
  drivers::GenicamScanner t(cam, clock, o);
  const auto r = t.configure();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, drivers::DriverErrorCode::BadSetting);
  EXPECT_NE(r.error().message().find("scanner.trigger_timeout_ms"), std::string_view::npos) << r.error().message();
}

TEST(GenicamScanner, ScanConvertsTheFrameDroppingInvalidPixels) {
  Machine m;
  m.run_ms(1);
  EXPECT_TRUE(m.s->connected());
  ASSERT_TRUE(m.s->trigger(m.cloud));
  EXPECT_FALSE(m.s->trigger(m.cloud));  // busy
  ASSERT_EQ(m.finish(), hal::ScanState::Ready);
  EXPECT_EQ(m.cloud.size(), 3u);
  EXPECT_FLOAT_EQ(m.cloud[2].x(), 5.f);
  m.s->acknowledge();
  EXPECT_EQ(m.s->poll(), hal::ScanState::Idle);
}

TEST(GenicamScanner, FrameTimeoutAtTheDeadlineThenReopens) {
  Machine m;
  m.run_ms(1);
  m.cam.frame_on_trigger = false;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  m.run_ms(999);
  EXPECT_EQ(m.s->poll(), hal::ScanState::Busy);  // not before the timeout
  m.run_ms(2);
  ASSERT_EQ(m.s->poll(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Timeout);
  EXPECT_EQ(m.cam.closes, 1);
  EXPECT_FALSE(m.s->connected());
  m.s->acknowledge();
  m.run_ms(99);
  EXPECT_EQ(m.cam.opens, 1);  // the back-off: 100 ms
  m.run_ms(2);
  EXPECT_EQ(m.cam.opens, 2);
  m.cam.frame_on_trigger = true;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  EXPECT_EQ(m.finish(), hal::ScanState::Ready);
}

TEST(GenicamScanner, ASlowOpenDoesNotEatTheFramesTimeout) {
  Machine m;
  m.cam.clock = &m.clock;
  m.cam.open_ms = 900;  // discovery by serial on a busy network
  m.cam.frame_on_trigger = false;
  ASSERT_TRUE(m.s->trigger(m.cloud));  // before the camera is open
  m.run_ms(1);
  EXPECT_TRUE(m.s->connected());
  m.run_ms(990);  // 1.9 s after the trigger, 0.99 s after the software trigger
  EXPECT_EQ(m.s->poll(), hal::ScanState::Busy);
  m.run_ms(20);
  ASSERT_EQ(m.s->poll(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Timeout);
}

TEST(GenicamScanner, IncompleteFrameFailsAfterItsRetriesAndReopensTheCamera) {
  Machine m;
  m.run_ms(1);
  m.cam.frame_fault = hal::CameraFault::Incomplete;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Incomplete);
  EXPECT_NE(std::string(m.s->reason()).find("missing packets"), std::string::npos) << m.s->reason();
  EXPECT_EQ(m.cam.triggers, 1 + m.opt.frame_retries);
  EXPECT_EQ(m.s->status().retried_frames, static_cast<std::uint64_t>(m.opt.frame_retries));
  // Three incomplete frames in a row: the stream is suspect, a new one is opened.
  EXPECT_EQ(m.cam.closes, 1);
  EXPECT_FALSE(m.s->connected());
  m.s->acknowledge();
  m.cam.frame_fault = hal::CameraFault::None;
  m.run_ms(150);  // the first reconnection delay (100 ms)
  EXPECT_TRUE(m.s->connected());
  EXPECT_EQ(m.cam.opens, 2);
  ASSERT_TRUE(m.s->trigger(m.cloud));
  EXPECT_EQ(m.finish(), hal::ScanState::Ready);
}

TEST(GenicamScanner, IncompleteFramesWithinTheRetriesGiveTheScan) {
  Machine m;
  ASSERT_EQ(m.opt.frame_retries, 2);
  m.run_ms(1);
  m.cam.frame_fault = hal::CameraFault::Incomplete;
  m.cam.faulty_frames = 2;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  ASSERT_EQ(m.finish(), hal::ScanState::Ready);
  EXPECT_EQ(m.cam.triggers, 3);
  EXPECT_EQ(m.cloud.size(), 3u);
  EXPECT_EQ(m.s->status().retried_frames, 2u);
  // The next scan has its retries again.
  m.s->acknowledge();
  m.cam.faulty_frames = 2;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  EXPECT_EQ(m.finish(), hal::ScanState::Ready);
  EXPECT_EQ(m.s->status().retried_frames, 4u);
}

TEST(GenicamScanner, NoRetriesFailsOnTheFirstIncompleteFrame) {
  Machine m(0);
  m.run_ms(1);
  m.cam.frame_fault = hal::CameraFault::Incomplete;
  m.cam.faulty_frames = 1;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.cam.triggers, 1);
  EXPECT_EQ(m.s->status().retried_frames, 0u);
}

TEST(GenicamScanner, LostCameraFailsTheScanAndReconnectsWithBackoff) {
  Machine m;
  m.run_ms(1);
  m.cam.frame_on_trigger = false;
  ASSERT_TRUE(m.s->trigger(m.cloud));
  m.run_ms(10);
  m.cam.lost_flag = true;  // Aravis's heartbeat gave up
  m.cam.open_ok = false;   // and the camera does not answer
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Lost);
  m.s->acknowledge();
  // Attempts at +100, +200, +400, +400 ms (capped).
  const int before = m.cam.opens;
  m.run_ms(1150);
  EXPECT_EQ(m.cam.opens - before, 4);
  // A scan while it is away fails after the frame timeout with its reason.
  ASSERT_TRUE(m.s->trigger(m.cloud));
  m.run_ms(500);
  EXPECT_EQ(m.s->poll(), hal::ScanState::Busy);
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::NotFound);
  EXPECT_NE(std::string(m.s->reason()).find("serial X"), std::string::npos) << m.s->reason();
  m.s->acknowledge();
  m.cam.open_ok = true;  // it comes back
  m.cam.frame_on_trigger = true;
  m.run_ms(500);
  EXPECT_TRUE(m.s->connected());
  ASSERT_TRUE(m.s->trigger(m.cloud));
  EXPECT_EQ(m.finish(), hal::ScanState::Ready);
}

TEST(GenicamScanner, FrameOfTheWrongSizeAndCapacity) {
  Machine m;
  m.run_ms(1);
  m.cam.frame.resize(12 * 3);  // announced 2 x 2
  ASSERT_TRUE(m.s->trigger(m.cloud));
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Frame);
  m.s->acknowledge();
  m.cam.frame.resize(12 * 4);
  cloud::PointCloud tiny(1);
  ASSERT_TRUE(m.s->trigger(tiny));
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Capacity);
}

TEST(GenicamScanner, TargetMeasurementIsNotSupported) {
  Machine m;
  m.run_ms(1);
  ASSERT_TRUE(m.s->trigger_target());
  ASSERT_EQ(m.finish(), hal::ScanState::Failed);
  EXPECT_EQ(m.s->last_error(), drivers::GenicamError::Unsupported);
  EXPECT_EQ(m.cam.triggers, 0);
}

}  // namespace
}  // namespace ovicut
