// ovicut run must not reach into the simulator.
#include "sim/can/virtual_can_bus.hpp"
