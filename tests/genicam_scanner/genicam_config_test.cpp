// [scanner] transport = "genicam": the camera by serial or by address, with
// exposure and pixel format; the strict loader's errors name the key.
#include <gtest/gtest.h>

#include <string>

#include "config/loader.hpp"
#include "drivers/genicam_scanner/genicam_scanner_options.hpp"

namespace ovicut {
namespace {

std::string with_scanner(const std::string& lines) {
  std::string text(config::embedded_sim_toml());
  const std::string from = "transport = \"none\"\naddress = \"127.0.0.1:47300\"\n";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), lines);
  return text;
}

std::string error_of(const std::string& text) {
  try {
    config::load_string(text, "t.toml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GenicamConfig, BySerial) {
  const auto c = config::load_string(
      with_scanner("transport = \"genicam\"\naddress = \"\"\nserial = \"PHO-123\"\nexposure_us = 8000\n"
                   "pixel_format = \"Coord3D_C16\"\n"),
      "t.toml");
  EXPECT_EQ(c.scanner.transport, config::ScannerTransport::Genicam);
  EXPECT_EQ(c.scanner.serial, "PHO-123");
  const auto cam = drivers::aravis_camera_options(c.scanner);
  EXPECT_EQ(cam.serial, "PHO-123");
  EXPECT_TRUE(cam.address.empty());
  EXPECT_EQ(cam.pixel_format, "Coord3D_C16");
  EXPECT_DOUBLE_EQ(cam.exposure_us, 8000);
  EXPECT_EQ(drivers::genicam_scanner_options(c.scanner).frame_timeout, hal::ms_to_ns(c.scanner.trigger_timeout_ms));
  EXPECT_EQ(drivers::genicam_scanner_options(c.scanner).frame_retries, 2);  // absent: 2
}

TEST(GenicamConfig, FrameRetriesAreReadAndBounded) {
  const std::string head =
      "transport = \"genicam\"\naddress = \"\"\nserial = \"S\"\nexposure_us = 0\n"
      "pixel_format = \"camera\"\n";
  const auto c = config::load_string(with_scanner(head + "frame_retries = 0\n"), "t.toml");
  EXPECT_EQ(drivers::genicam_scanner_options(c.scanner).frame_retries, 0);
  EXPECT_NE(error_of(with_scanner(head + "frame_retries = 6\n")).find("scanner.frame_retries"), std::string::npos);
  EXPECT_NE(error_of(with_scanner(head + "frame_retries = -1\n")).find("scanner.frame_retries"), std::string::npos);
  // Not a key of the bridge.
  EXPECT_NE(error_of(with_scanner("transport = \"tcp\"\naddress = \"127.0.0.1:47300\"\nframe_retries = 1\n"))
                .find("scanner.frame_retries"),
            std::string::npos);
}

TEST(GenicamConfig, ByAddressAsTheCameraIs) {
  const auto c = config::load_string(
      with_scanner("transport = \"genicam\"\naddress = \"192.168.20.10\"\nserial = \"\"\nexposure_us = 0\n"
                   "pixel_format = \"camera\"\n"),
      "t.toml");
  const auto cam = drivers::aravis_camera_options(c.scanner);
  EXPECT_EQ(cam.address, "192.168.20.10");
  EXPECT_TRUE(cam.pixel_format.empty());
}

TEST(GenicamConfig, RefusalsNameTheKey) {
  const std::string tail = "exposure_us = 0\npixel_format = \"camera\"\n";
  EXPECT_NE(
      error_of(with_scanner("transport = \"genicam\"\naddress = \"\"\nserial = \"\"\n" + tail)).find("scanner.serial"),
      std::string::npos);
  EXPECT_NE(error_of(with_scanner("transport = \"genicam\"\naddress = \"10.0.0.1\"\nserial = \"S\"\n" + tail))
                .find("scanner.serial"),
            std::string::npos);
  EXPECT_NE(error_of(with_scanner("transport = \"genicam\"\naddress = \"10.0.0.1:3956\"\nserial = \"\"\n" + tail))
                .find("scanner.address"),
            std::string::npos);
  EXPECT_NE(error_of(with_scanner("transport = \"genicam\"\naddress = \"\"\nserial = \"S\"\n")).find("exposure_us"),
            std::string::npos);
  EXPECT_NE(error_of(with_scanner("transport = \"genicam\"\naddress = \"\"\nserial = \"S\"\nexposure_us = 0\n"
                                  "pixel_format = \"Mono8\"\n"))
                .find("scanner.pixel_format"),
            std::string::npos);
  // The camera's keys under another transport are unknown keys, not ignored.
  EXPECT_NE(error_of(with_scanner("transport = \"tcp\"\naddress = \"127.0.0.1:47300\"\nserial = \"S\"\n"))
                .find("scanner.serial"),
            std::string::npos);
  // A misspelt key is named.
  EXPECT_NE(error_of(with_scanner("transport = \"genicam\"\naddress = \"\"\nserial = \"S\"\nexposure = 0\n" + tail))
                .find("scanner.exposure"),
            std::string::npos);
}

}  // namespace
}  // namespace ovicut
