// The Coord3D conversion (algo/scan3d) against known geometry: a plane and a
// sphere rendered by a pinhole camera, encoded in both pixel formats.
#include "algo/scan3d/coord3d_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

namespace ovicut::scan3d {
namespace {

constexpr std::uint32_t kW = 64, kH = 48;
constexpr double kF = 80.0, kCu = 31.5, kCv = 23.5;
constexpr auto kAbc = static_cast<std::uint32_t>(Coord3dFormat::ABC32f);
constexpr auto kC16 = static_cast<std::uint32_t>(Coord3dFormat::C16);

// The depth z of the first hit along pixel (u, v)'s ray, if any.
using Scene = std::optional<double> (*)(double rx, double ry);

std::optional<double> plane(double, double) { return 700.0; }

constexpr double kR = 150.0, kCz = 800.0;  // sphere centre (0, 0, kCz)
std::optional<double> sphere(double rx, double ry) {
  // ray (rx, ry, 1) t; |ray t - c|^2 = R^2
  const double a = rx * rx + ry * ry + 1, b = -2 * kCz, c = kCz * kCz - kR * kR;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  return (-b - std::sqrt(disc)) / (2 * a);  // z = t
}

struct Frame {
  std::vector<std::byte> bytes;
  FrameView view() const { return {fmt, kW, kH, bytes.data(), bytes.size()}; }
  std::uint32_t fmt = 0;
  int hits = 0;
};

Frame render(Scene scene, std::uint32_t fmt, const Scan3dParams& p) {
  Frame f;
  f.fmt = fmt;
  f.bytes.resize(std::size_t{kW} * kH * bytes_per_pixel(fmt));
  for (std::uint32_t v = 0; v < kH; ++v) {
    for (std::uint32_t u = 0; u < kW; ++u) {
      const double rx = (u - kCu) / kF, ry = (v - kCv) / kF;
      const auto z = scene(rx, ry);
      std::byte* px = f.bytes.data() + (std::size_t{v} * kW + u) * bytes_per_pixel(fmt);
      if (z) ++f.hits;
      if (fmt == kAbc) {
        const float xyz[3] = {z ? static_cast<float>(rx * *z) : 0.f, z ? static_cast<float>(ry * *z) : 0.f,
                              z ? static_cast<float>(*z) : static_cast<float>(p.invalid_value)};
        std::memcpy(px, xyz, sizeof xyz);
      } else {
        const auto raw = static_cast<std::uint16_t>(z ? std::round((*z - p.offset) / p.scale) : p.invalid_value);
        std::memcpy(px, &raw, 2);
      }
    }
  }
  return f;
}

Scan3dParams c16_params() {
  Scan3dParams p;
  p.scale = 0.05;  // mm per count: 0..65535 covers 300..3577 mm
  p.offset = 300.0;
  p.focal_length_px = kF;
  p.principal_u_px = kCu;
  p.principal_v_px = kCv;
  p.invalid_flag = true;
  p.invalid_value = 0;
  return p;
}

TEST(Coord3dFrame, C16PlaneWithinQuantisation) {
  const auto p = c16_params();
  const auto f = render(plane, kC16, p);
  cloud::PointCloud out(kW * kH);
  const auto r = convert_frame(f.view(), p, out);
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->points, std::size_t{kW} * kH);
  EXPECT_EQ(r->invalid, 0u);
  // z within half a count; x, y scale with the ray's slope.
  const double dz = p.scale / 2 + 1e-6;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto u = static_cast<double>(i % kW), v = static_cast<double>(i / kW);
    EXPECT_NEAR(out[i].z(), 700.0, dz);
    EXPECT_NEAR(out[i].x(), (u - kCu) / kF * 700.0, dz * std::abs(u - kCu) / kF + 1e-3);
    EXPECT_NEAR(out[i].y(), (v - kCv) / kF * 700.0, dz * std::abs(v - kCv) / kF + 1e-3);
  }
}

TEST(Coord3dFrame, C16SphereWithinQuantisationAndMissesDropped) {
  const auto p = c16_params();
  const auto f = render(sphere, kC16, p);
  ASSERT_GT(f.hits, 100);
  ASSERT_LT(f.hits, static_cast<int>(kW * kH));  // some pixels miss: invalid
  cloud::PointCloud out(kW * kH);
  const auto r = convert_frame(f.view(), p, out);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->points, static_cast<std::size_t>(f.hits));
  EXPECT_EQ(r->invalid, kW * kH - static_cast<std::size_t>(f.hits));
  for (const auto& q : out.points()) {
    const double d = std::sqrt(q.x() * q.x() + q.y() * q.y() + (q.z() - kCz) * (q.z() - kCz));
    EXPECT_NEAR(d, kR, p.scale);  // half a count along the ray, ~1.3x in the worst corner
  }
}

TEST(Coord3dFrame, Abc32fSphereDirectly) {
  Scan3dParams p;  // scale 1, offset 0
  p.invalid_flag = true;
  p.invalid_value = 0;
  const auto f = render(sphere, kAbc, p);
  cloud::PointCloud out(kW * kH);
  const auto r = convert_frame(f.view(), p, out);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->points, static_cast<std::size_t>(f.hits));
  for (const auto& q : out.points()) {
    const double d = std::sqrt(q.x() * q.x() + q.y() * q.y() + (q.z() - kCz) * (q.z() - kCz));
    EXPECT_NEAR(d, kR, 1e-3);  // float precision only
  }
}

TEST(Coord3dFrame, Abc32fPlaneWithScaleAndOffset) {
  Scan3dParams p;
  p.scale = 2.0;
  p.offset = 10.0;
  const auto f = render(plane, kAbc, Scan3dParams{});
  cloud::PointCloud out(kW * kH);
  const auto r = convert_frame(f.view(), p, out);
  ASSERT_TRUE(r);
  for (const auto& q : out.points()) EXPECT_NEAR(q.z(), 700.0 * 2 + 10, 1e-3);
}

TEST(Coord3dFrame, NanIsInvalidEvenWithoutTheFlag) {
  std::vector<std::byte> b(12 * 2);
  const float pts[6] = {1, 2, 3, NAN, 0, 5};
  std::memcpy(b.data(), pts, sizeof pts);
  cloud::PointCloud out(4);
  const auto r = convert_frame({kAbc, 2, 1, b.data(), b.size()}, Scan3dParams{}, out);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->points, 1u);
  EXPECT_EQ(r->invalid, 1u);
  EXPECT_FLOAT_EQ(out[0].z(), 3.f);
}

TEST(Coord3dFrame, InvalidValueOnlyWhenFlagged) {
  auto p = c16_params();
  std::vector<std::byte> b(2 * 4);  // four pixels of raw 0
  cloud::PointCloud out(8);
  auto r = convert_frame({kC16, 4, 1, b.data(), b.size()}, p, out);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->points, 0u);
  EXPECT_EQ(r->invalid, 4u);
  p.invalid_flag = false;  // then 0 is a real depth: offset
  r = convert_frame({kC16, 4, 1, b.data(), b.size()}, p, out);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->points, 4u);
  EXPECT_NEAR(out[0].z(), 300.0, 1e-4);
}

TEST(Coord3dFrame, SizeNotMatchingFormatRefused) {
  const auto p = c16_params();
  auto f = render(plane, kC16, p);
  cloud::PointCloud out(kW * kH);
  FrameView v = f.view();
  v.size -= 2;  // one pixel short
  auto r = convert_frame(v, p, out);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), FrameError::SizeMismatch);
  EXPECT_TRUE(out.empty());
  v = f.view();
  v.pixel_format = kAbc;  // C16 bytes announced as ABC32f: 6x too short
  r = convert_frame(v, p, out);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), FrameError::SizeMismatch);
  v.pixel_format = 0x01080001u;  // Mono8
  r = convert_frame(v, p, out);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), FrameError::UnknownFormat);
}

TEST(Coord3dFrame, BadParamsAndCapacity) {
  auto p = c16_params();
  const auto f = render(plane, kC16, p);
  cloud::PointCloud out(kW * kH);
  p.focal_length_px = 0;
  auto r = convert_frame(f.view(), p, out);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), FrameError::BadParams);
  p = c16_params();
  cloud::PointCloud small(100);
  r = convert_frame(f.view(), p, small);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), FrameError::Capacity);
  EXPECT_EQ(small.size(), 100u);
}

}  // namespace
}  // namespace ovicut::scan3d
