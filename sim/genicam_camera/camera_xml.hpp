#pragma once
// The GenICam description of the camera simulator: our own XML (GenApi
// schema 1.0), declaring the device, image format (Width, Height, and
// PixelFormat with Coord3D_ABC32f and Coord3D_C16 only), acquisition with a
// software trigger, ExposureTime, and the SFNC 3D features
// (Scan3dDistanceUnit, Scan3dCoordinateSelector, Scan3dCoordinateScale,
// Scan3dCoordinateOffset, Scan3dInvalidDataFlag, Scan3dInvalidDataValue,
// Scan3dFocalLength, Scan3dPrincipalPointU/V) on the register map of
// camera_registers.hpp. The 3D values are read-only registers the
// simulator writes once, at start.
#include <cstdint>
#include <string>

namespace ovicut::sim {

std::string genicam_camera_xml(std::uint32_t sensor_width, std::uint32_t sensor_height);

}  // namespace ovicut::sim
