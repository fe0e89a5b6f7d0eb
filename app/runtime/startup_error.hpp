#pragma once
// A failure while the controller starts (a port, a device, a file the world
// refused). Start-up code only: once the control cycle runs, errors are values.
#include <stdexcept>

namespace ovicut::app {

struct StartupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ovicut::app
