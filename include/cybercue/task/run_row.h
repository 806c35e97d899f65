#pragma once
// The tracking task's logged record of one tick (roll_tracking_task.h
// produces it; io/run_csv.h writes and reads it). Angles rad, rates rad/s,
// positions and lengths m.
#include <cstdint>

#include "cybercue/platform/motion_system.h"

namespace cybercue::task {

// One logged row: the state at t_k and the stick applied from t_k on.
struct RunRow {
  int64_t k = 0;
  double t = 0.0;
  double ft = 0.0, fd = 0.0, phi = 0.0, e = 0.0, phi_w = 0.0;  // rad
  double u = 0.0;
  double p = 0.0, p_dot = 0.0;  // rad/s, rad/s^2
  // Motion platform (filled once the platform stage is configured):
  double pose[6] = {0, 0, 0, 0, 0, 0};  // setpoint x,y,z (m), roll,pitch,yaw (rad)
  double legs[6] = {0, 0, 0, 0, 0, 0};  // leg length setpoints, m
  bool limited = false;                 // the limiter acted on this tick
  platform::Phase phase = platform::Phase::kRunning;
};

}  // namespace cybercue::task
