#pragma once
// What the simulator pilot feels: specific force and angular rate at the
// pilot reference point, in cabin (platform) axes, gravity included, from the
// platform's pose trajectory (setpoints, or the FK of the modelled legs).
//
// Pose q_k = (x, y, z, roll, pitch, yaw) relative to neutral (m, rad; base
// axes x fwd, y right, z down; R = Rz(yaw) Ry(pitch) Rx(roll)), sampled at dt.
// The point sits at r (m, platform frame) from the platform origin. Per tick,
// by central differences (second order, no phase error):
//   p_k   = (x, y, z)_k + R_k r                  position of the point, base frame
//   a     = (p_{k+1} - 2 p_k + p_{k-1}) / dt^2    m/s^2, base frame
//   beta' = (beta_{k+1} - beta_{k-1}) / (2 dt)    Euler rates, rad/s
//   f     = R_k^T (a - g e_z) + g e_z             specific force minus its level
//                                                 1 g (0,0,-g), m/s^2, cabin axes
//   (p, q, r) = (phi' - sin(theta) psi',
//               cos(phi) theta' + sin(phi) cos(theta) psi',
//              -sin(phi) theta' + cos(phi) cos(theta) psi')   body rates, rad/s
// so a static tilt gives f_x = g sin(theta), f_y = -g sin(phi) cos(theta), and
// the output is comparable with washout::AircraftMotion (zero at rest). The
// central difference needs the next pose: the cue of tick k is available
// after pose k+1 (one tick of latency, reported with its own tick index).
// Gain error of the differences for a sine: (sin(w dt/2)/(w dt/2))^2 on f,
// sin(w dt)/(w dt) on the rates: -0.02 and -0.04 dB at 15.85 rad/s, dt = 0.01.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "cybercue/washout/aircraft_motion.h"

namespace cybercue::cueing {

struct SimCue {
  double fx = 0.0, fy = 0.0, fz = 0.0;  // m/s^2, cabin axes, minus level 1 g
  double p = 0.0, q = 0.0, r = 0.0;     // rad/s, cabin axes
  double operator[](int i) const { return i == 0 ? fx : i == 1 ? fy : i == 2 ? fz : i == 3 ? p : i == 4 ? q : r; }
};

// The cue at the middle of three consecutive poses. Runs in the tick: no
// allocation, no locks.
SimCue CueFromPoses(const washout::Pose& prev, const washout::Pose& now, const washout::Pose& next,
                    const Eigen::Vector3d& point, double dt) noexcept;

class SimulatorCue {
 public:
  // Throws InputError for dt <= 0 or a non-finite point.
  SimulatorCue(const Eigen::Vector3d& point, double dt);
  void Reset() noexcept { n_ = 0; }
  // Feeds pose k. From the third pose on returns true with *cue the cue of
  // tick k-1. Runs in the tick: no allocation, no locks.
  bool Step(const washout::Pose& pose, SimCue* cue) noexcept;

 private:
  Eigen::Vector3d point_;
  double dt_;
  washout::Pose q_[3];
  int64_t n_ = 0;
};

// Whole trajectory, one cue per pose; the end samples (no neighbour) repeat
// their neighbour's cue. Empty for fewer than 3 poses.
std::vector<SimCue> CueTrajectory(const std::vector<washout::Pose>& poses, const Eigen::Vector3d& point, double dt);

}  // namespace cybercue::cueing
