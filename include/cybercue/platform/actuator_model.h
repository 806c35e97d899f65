#pragma once
// Optional motion-system model: each leg follows its setpoint through a
// transport delay and second-order actuator dynamics,
//   l_d(t) = l_cmd(t - tau)                                   (delay, s)
//   l''   = w^2 (l_d - l) - 2 zeta w l',   w = 2 pi bandwidth_hz  (rad/s)
// discretised exactly for l_cmd linear between samples (first-order hold).
// A fractional delay puts a kink of the delayed input inside the tick (at the
// delayed sample); the step is then split there into two exact sub-steps, so
// any delay is exact, not only whole ticks. States are physical (l in m, l' in m/s), so Reset() can put the
// legs at rest anywhere.
#include <vector>

#include <Eigen/Core>

#include "cybercue/platform/platform_config.h"
#include "cybercue/platform/stewart.h"

namespace cybercue::platform {

class ActuatorModel {
 public:
  // Throws InputError for a non-positive bandwidth or damping, negative delay.
  ActuatorModel(const MotionModelParams& p, double dt);

  // All legs at rest at `legs` (and the delay line full of `legs`).
  void Reset(const Legs& legs) noexcept;
  // Advances one tick with the setpoint of this tick; returns the modelled
  // legs at this tick. Runs in the tick: no allocation, no locks.
  const Legs& Step(const Legs& cmd) noexcept;
  const Legs& legs() const { return l_; }
  const Legs& rates() const { return v_; }

 private:
  struct Foh {
    Eigen::Matrix2d phi;
    Eigen::Vector2d g0, g1;
  };
  Foh full_, first_, second_;  // dt; f dt and (1-f) dt for a fractional delay
  int delay_int_ = 0;          // whole ticks of delay
  double delay_frac_ = 0.0;
  std::vector<Legs> ring_;  // last delay_int_ + 2 commands, preallocated
  size_t head_ = 0;         // index of the newest command
  Legs l_, v_;
};

}  // namespace cybercue::platform
