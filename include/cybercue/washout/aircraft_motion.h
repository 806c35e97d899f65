#pragma once
// What the aircraft model hands the motion-cueing stage each tick, and the
// 6-DOF motion cue the washout produces.
//
// Axes are aerospace body axes: x forward, y right, z down.
#include <Eigen/Core>

#include "cybercue/units.h"

namespace cybercue::washout {

// Aircraft motion at tick k. DOFs that the aircraft model does not have are
// zero (the roll-tracking task supplies phi, p and p_dot only).
struct AircraftMotion {
  // Specific force in body axes minus its 1 g level-flight value (0, 0, -g):
  // zero in steady level flight. m/s^2.
  double fx = 0.0, fy = 0.0, fz = 0.0;
  double p = 0.0, q = 0.0, r = 0.0;              // body angular rates, rad/s
  double p_dot = 0.0, q_dot = 0.0, r_dot = 0.0;  // body angular accelerations, rad/s^2
  double phi = 0.0, theta = 0.0, psi = 0.0;      // Euler attitude, rad
};

// A platform pose relative to neutral: x, y, z (m, displacement of the
// platform origin from its neutral position, base axes x fwd / y right /
// z down) and roll, pitch, yaw (rad, R = Rz(yaw) Ry(pitch) Rx(roll)).
using Pose = Eigen::Matrix<double, 6, 1>;

enum PoseIndex : int { kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

// Standard gravity, m/s^2 (tilt coordination): units.h.
using cybercue::kGravity;

}  // namespace cybercue::washout
