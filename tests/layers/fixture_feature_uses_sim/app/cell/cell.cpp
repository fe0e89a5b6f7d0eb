// A feature of the controller must not reach the simulator.
#include "sim/robot/robot_simulator.hpp"
