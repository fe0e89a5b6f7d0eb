#include "algo/kinematics/robot_models.hpp"

#include "algo/base/pose.hpp"

namespace ovicut::kin {
namespace {

Joints deg(double j1, double j2, double j3, double j4, double j5, double j6) {
  return {deg2rad(j1), deg2rad(j2), deg2rad(j3), deg2rad(j4), deg2rad(j5), deg2rad(j6)};
}

OpwParameters abb(double a1, double a2, double b, double c1, double c2, double c3, double c4) {
  OpwParameters p;
  p.a1 = a1;
  p.a2 = a2;
  p.b = b;
  p.c1 = c1;
  p.c2 = c2;
  p.c3 = c3;
  p.c4 = c4;
  p.offsets = deg(0, 0, -90, 0, 0, 0);
  p.signs = {1, 1, 1, 1, 1, 1};
  return p;
}

}  // namespace

OpwParameters irb1600_10_145_parameters() { return abb(150, 0, 0, 486.5, 700, 600, 65); }

JointLimits irb1600_10_145_limits() {
  return {deg(-180, -90, -245, -200, -115, -400), deg(180, 150, 65, 200, 115, 400)};
}

Joints irb1600_10_145_speeds() { return deg(180, 180, 185, 385, 400, 460); }

OpwParameters irb6700_200_260_parameters() { return abb(320, -200, 0, 780, 1125, 1142.5, 200); }

JointLimits irb6700_200_260_limits() {
  return {deg(-170, -65, -180, -300, -130, -360), deg(170, 85, 70, 300, 130, 360)};
}

Joints irb6700_200_260_speeds() { return deg(110, 110, 110, 190, 150, 210); }

}  // namespace ovicut::kin
