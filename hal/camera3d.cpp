#include "hal/camera3d.hpp"

namespace ovicut::hal {

const char* to_string(CameraFault f) {
  switch (f) {
    case CameraFault::None:
      return "none";
    case CameraFault::NotFound:
      return "camera not found";
    case CameraFault::OpenFailed:
      return "camera cannot be opened";
    case CameraFault::Incomplete:
      return "incomplete frame";
    case CameraFault::Lost:
      return "camera lost";
  }
  return "?";
}

}  // namespace ovicut::hal
