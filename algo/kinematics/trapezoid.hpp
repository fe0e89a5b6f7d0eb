#pragma once
// Trapezoidal motion profiles: a move of length L at most speed v and
// acceleration a (accelerate, cruise, decelerate; a triangle when the move is
// too short to reach v), and the synchronised joint move built from it: all
// six axes share one normalised profile, so they start and stop together and
// none exceeds its own speed or acceleration (how an industrial controller
// interpolates a joint move). Pure computation.
#include "algo/kinematics/opw_parameters.hpp"

namespace ovicut::kin {

struct Trapezoid {
  double length = 0;   // L
  double v_peak = 0;   // the highest speed reached (<= v)
  double accel = 0;    // a
  double t_accel = 0;  // time to v_peak (and from it to rest)
  double t_total = 0;  // the whole move
};

// A rest-to-rest move of length L >= 0 (v, a > 0).
Trapezoid make_trapezoid(double length, double v, double a);
// Distance travelled at time t (clamped to [0, t_total]).
double trapezoid_position(const Trapezoid& p, double t);
// Speed at time t.
double trapezoid_speed(const Trapezoid& p, double t);

// The synchronised joint move from a to b: a trapezoid of length 1 in the
// normalised coordinate s (q = a + s (b - a)), its speed and acceleration the
// largest every axis allows (v_i / |d_i|, a_i / |d_i|). A zero move has
// t_total 0; a moving axis without a positive limit gives an infinite time.
Trapezoid joint_move_profile(const Joints& a, const Joints& b, const Joints& speed, const Joints& accel);

}  // namespace ovicut::kin
