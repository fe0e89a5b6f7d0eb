#include "algo/scan3d/coord3d_frame.hpp"

#include <cmath>
#include <cstring>

namespace ovicut::scan3d {

std::size_t bytes_per_pixel(std::uint32_t pfnc) {
  switch (static_cast<Coord3dFormat>(pfnc)) {
    case Coord3dFormat::ABC32f:
      return 12;
    case Coord3dFormat::C16:
      return 2;
  }
  return 0;
}

const char* format_name(std::uint32_t pfnc) {
  switch (static_cast<Coord3dFormat>(pfnc)) {
    case Coord3dFormat::ABC32f:
      return "Coord3D_ABC32f";
    case Coord3dFormat::C16:
      return "Coord3D_C16";
  }
  return "unknown";
}

const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::None:
      return "none";
    case FrameError::UnknownFormat:
      return "pixel format is not Coord3D_ABC32f or Coord3D_C16";
    case FrameError::SizeMismatch:
      return "frame size does not match width x height x pixel size";
    case FrameError::BadParams:
      return "Scan3d parameters cannot describe a camera (scale 0, focal length <= 0)";
    case FrameError::Capacity:
      return "more points than the reserved cloud holds";
  }
  return "?";
}

namespace {

bool sane(const FrameView& f, const Scan3dParams& p) {
  if (!std::isfinite(p.scale) || p.scale == 0 || !std::isfinite(p.offset)) return false;
  if (f.pixel_format == static_cast<std::uint32_t>(Coord3dFormat::C16)) {
    return std::isfinite(p.focal_length_px) && p.focal_length_px > 0 && std::isfinite(p.principal_u_px) &&
           std::isfinite(p.principal_v_px);
  }
  return true;
}

template <typename T>
T load(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // unaligned and strict-aliasing safe; little-endian host (x86-64, aarch64)
  return v;
}

}  // namespace

Expected<FrameResult, FrameError> convert_frame(const FrameView& f, const Scan3dParams& p, cloud::PointCloud& out) {
  out.clear();
  const std::size_t bpp = bytes_per_pixel(f.pixel_format);
  if (bpp == 0) return unexpected(FrameError::UnknownFormat);
  const std::size_t pixels = std::size_t{f.width} * f.height;
  if (f.data == nullptr || f.size != pixels * bpp) return unexpected(FrameError::SizeMismatch);
  if (!sane(f, p)) return unexpected(FrameError::BadParams);

  FrameResult r;
  const bool abc = f.pixel_format == static_cast<std::uint32_t>(Coord3dFormat::ABC32f);
  const double inv_f = abc ? 0.0 : 1.0 / p.focal_length_px;
  for (std::uint32_t v = 0; v < f.height; ++v) {
    for (std::uint32_t u = 0; u < f.width; ++u) {
      const std::byte* px = f.data + (std::size_t{v} * f.width + u) * bpp;
      double x, y, z;
      if (abc) {
        const float a = load<float>(px), b = load<float>(px + 4), c = load<float>(px + 8);
        if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) ||
            (p.invalid_flag && static_cast<double>(c) == p.invalid_value)) {
          ++r.invalid;
          continue;
        }
        x = a * p.scale + p.offset;
        y = b * p.scale + p.offset;
        z = c * p.scale + p.offset;
      } else {
        const std::uint16_t c = load<std::uint16_t>(px);
        if (p.invalid_flag && static_cast<double>(c) == p.invalid_value) {
          ++r.invalid;
          continue;
        }
        z = c * p.scale + p.offset;
        x = (u - p.principal_u_px) * z * inv_f;
        y = (v - p.principal_v_px) * z * inv_f;
      }
      if (!out.push_back(cloud::Point(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)))) {
        r.points = out.size();
        return unexpected(FrameError::Capacity);
      }
    }
  }
  r.points = out.size();
  return r;
}

}  // namespace ovicut::scan3d
