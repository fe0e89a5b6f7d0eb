#pragma once
// Coord3D frames: the 3D output of a GenICam camera (SFNC 3D, "Scan3d"
// features) turned into points in the scanner frame {S}, in mm. Pure code: no
// I/O, no allocation (the points go into a cloud reserved by the caller).
//
// Pixel formats (PFNC codes; data little-endian, rows top to bottom, no padding):
// - Coord3D_ABC32f (0x026000C0): per pixel three float32 A B C, the point's
//   x y z in {S} ("directly": scale 1 and offset 0 in practice; each
//   coordinate is still mapped as value * scale + offset).
// - Coord3D_C16 (0x011000B8): per pixel one uint16 C, a range image; the
//   depth z = C * scale + offset, and the point is on the pixel's ray through
//   the pinhole model: x = (u - cu) * z / f, y = (v - cv) * z / f, with u, v
//   the pixel's column and row (pixel centres at integers, as SFNC's
//   Scan3dPrincipalPointU/V), f = Scan3dFocalLength in pixels.
//
// Invalid pixels are dropped: when Scan3dInvalidDataFlag is set, a pixel
// whose C equals Scan3dInvalidDataValue (raw C16 value, or the float C
// before scale) is invalid; any non-finite coordinate is invalid always.
//
// Refused (nothing converted, the cloud left empty): a frame whose size is
// not width * height * bytes-per-pixel, an unknown pixel format, parameters
// that cannot describe a camera (scale 0 or not finite, f <= 0 for C16).
// A frame with more valid points than the cloud's capacity fills the cloud
// and reports Capacity (the cell never plans on a clipped scan).
#include <cstddef>
#include <cstdint>

#include "algo/base/expected.hpp"
#include "algo/cloud/point_cloud.hpp"

namespace ovicut::scan3d {

enum class Coord3dFormat : std::uint32_t { ABC32f = 0x026000C0u, C16 = 0x011000B8u };

// Bytes per pixel of a PFNC pixel format code; 0 for a format not handled here.
std::size_t bytes_per_pixel(std::uint32_t pfnc);
// Name as SFNC spells it ("Coord3D_ABC32f", "Coord3D_C16"), or "unknown".
const char* format_name(std::uint32_t pfnc);

// The camera's Scan3d parameters, as read from its GenICam features.
struct Scan3dParams {
  double scale = 1.0;          // Scan3dCoordinateScale (mm per unit)
  double offset = 0.0;         // Scan3dCoordinateOffset (mm)
  double focal_length_px = 0;  // Scan3dFocalLength (C16 only)
  double principal_u_px = 0;   // Scan3dPrincipalPointU (C16 only)
  double principal_v_px = 0;   // Scan3dPrincipalPointV (C16 only)
  bool invalid_flag = false;   // Scan3dInvalidDataFlag
  double invalid_value = 0;    // Scan3dInvalidDataValue (raw units)
};

struct FrameView {
  std::uint32_t pixel_format = 0;  // PFNC code
  std::uint32_t width = 0, height = 0;
  const std::byte* data = nullptr;
  std::size_t size = 0;  // bytes received
};

enum class FrameError : std::uint8_t { None, UnknownFormat, SizeMismatch, BadParams, Capacity };
const char* to_string(FrameError e);

struct FrameResult {
  std::size_t points = 0;   // valid points written
  std::size_t invalid = 0;  // pixels dropped as invalid
};

// Converts one frame into `out` (cleared first; never grows past its capacity).
Expected<FrameResult, FrameError> convert_frame(const FrameView& frame, const Scan3dParams& params,
                                                cloud::PointCloud& out);

}  // namespace ovicut::scan3d
