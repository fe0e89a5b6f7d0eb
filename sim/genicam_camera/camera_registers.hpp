#pragma once
// The camera simulator's register map: Aravis's fake camera serves its
// memory (ARV_FAKE_CAMERA_MEMORY_SIZE bytes, big-endian) and acts on the
// registers it knows (width 0x100, height 0x104, pixel format 0x128,
// acquisition 0x124, trigger 0x300..0x30c, exposure 0x120, sensor size
// 0x118/0x11c); the SFNC 3D block at 0x400 is ours, written by the simulator
// and read through our GenICam XML (camera_xml.cpp).
#include <cstdint>

namespace ovicut::sim::genicam_regs {

inline constexpr std::uint32_t kScale = 0x400;          // float64: Scan3dCoordinateScale, mm per count
inline constexpr std::uint32_t kOffset = 0x408;         // float64: Scan3dCoordinateOffset, mm
inline constexpr std::uint32_t kFocalLength = 0x410;    // float64: Scan3dFocalLength, px
inline constexpr std::uint32_t kPrincipalU = 0x418;     // float64: Scan3dPrincipalPointU, px
inline constexpr std::uint32_t kPrincipalV = 0x420;     // float64: Scan3dPrincipalPointV, px
inline constexpr std::uint32_t kInvalidValue = 0x428;   // float64: Scan3dInvalidDataValue
inline constexpr std::uint32_t kInvalidFlag = 0x430;    // uint32: Scan3dInvalidDataFlag
inline constexpr std::uint32_t kCoordSelector = 0x434;  // uint32: Scan3dCoordinateSelector (A 0, B 1, C 2)

}  // namespace ovicut::sim::genicam_regs
