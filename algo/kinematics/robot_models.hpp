#pragma once
// The two arms of the cell with the defaults of spec robots.md: OPW
// parameters (mm), joint offsets 0, 0, -90, 0, 0, 0 deg and sign corrections
// +1 (convention in opw_parameters.hpp), joint limits of the paper's Table 1
// (rad) and joint speeds (rad/s) for motion-time estimates. A plant's
// configuration may override every value; these are the shipped defaults.
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::kin {

// ABB IRB 1600-10/1.45, the scanning robot.
OpwParameters irb1600_10_145_parameters();
JointLimits irb1600_10_145_limits();
Joints irb1600_10_145_speeds();

// ABB IRB 6700-200/2.60, the cutting robot.
OpwParameters irb6700_200_260_parameters();
JointLimits irb6700_200_260_limits();
Joints irb6700_200_260_speeds();

}  // namespace ovicut::kin
