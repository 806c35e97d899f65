#pragma once
// The tracking task's tick, shared by simulate, replay, host and the tests.
// Sample period dt (default 0.01 s). At tick k:
//   ft[k] = target(t_k), fd[k] = disturbance(t_k)            (rad)
//   phi[k] = aircraft roll at t_k,  e[k] = ft[k] - phi[k]    (rad)
//   motion: the washout chain (by default the seed's Eq. (1) for the
//   condition), the smooth limiter and the inverse kinematics of the Stewart
//   platform turn (phi, p, p_dot) into a pose and six leg setpoints;
//   phi_w[k] = the platform roll setpoint (or the modelled platform's roll
//   when the motion-system model is on)                      (rad)
//   the stick u[k] is held over [t_k, t_{k+1}) by the aircraft.
// Drivers call observation() to get what a pilot perceives at t_k, ask their
// stick source for u[k], then Step(u[k]). Step() never allocates, locks or
// blocks, so one implementation serves both offline and real-time use, and
// replay equals host to the last bit.
#include <cstdint>
#include <memory>

#include <optional>

#include "cybercue/aircraft/aircraft_model.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/washout/chain.h"
#include "cybercue/signal/multisine.h"
#include "cybercue/task/run_row.h"
#include "cybercue/task/stick_source.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::task {

struct TaskParams {
  double dt = 0.01;               // s
  double duration = 90.0;         // s
  double window = 81.92;          // s, measurement window at the end of the run
  signal::Multisine target;       // ft, rad
  signal::Multisine disturbance;  // fd, rad, roll-equivalent (Table 1)
  signal::TransferFunction aircraft_tf;
  double stick_gain = 1.0;
  aircraft::IntegratorParams integrator;

  int64_t ticks() const;                               // duration / dt
  int64_t window_ticks() const;                        // window / dt
  aircraft::AircraftParams AircraftParamsFor() const;  // pre-shapes fd
};

// The motion side of the task: the platform and, optionally, a washout chain
// that replaces the condition's Eq. (1) one-block chain.
struct MotionSetup {
  platform::PlatformConfig platform;
  std::optional<washout::ChainSpec> chain;
  // (config::DefaultMotionSetup() gives the shipped platform with Eq. (1).)
};

class RollTrackingTask {
 public:
  RollTrackingTask(const TaskParams& params, const washout::Condition& condition, const MotionSetup& motion);
  RollTrackingTask(const RollTrackingTask&) = delete;
  RollTrackingTask& operator=(const RollTrackingTask&) = delete;

  // Back to tick 0 at rest, platform at neutral and running. Does not
  // allocate, so the host may call it in its loop between engage and run.
  void Reset() noexcept;
  // What a pilot perceives at t_k. Valid until the next Step(). Runs in the
  // tick.
  const Observation& observation() const noexcept { return obs_; }
  // The row for tick k with u applied; call before Step(u). Runs in the tick:
  // no allocation.
  RunRow Row(double u) const noexcept;
  // Applies u over [t_k, t_{k+1}) and moves to k+1. Runs in the tick: no
  // allocation, no locks, no blocking.
  void Step(double u) noexcept;

  int64_t tick() const { return obs_.k; }
  bool failed() const { return aircraft_.failed(); }
  const TaskParams& params() const { return params_; }
  const washout::Condition& condition() const { return condition_; }
  const aircraft::AircraftModel& aircraft() const { return aircraft_; }
  // The platform side, e.g. for a host's engage and park ramps around a run.
  platform::MotionSystem& motion() { return motion_; }
  const platform::MotionSystem& motion() const { return motion_; }

 private:
  void Observe() noexcept;

  TaskParams params_;
  washout::Condition condition_;
  aircraft::AircraftModel aircraft_;
  platform::MotionSystem motion_;
  Observation obs_;
  double p_ = 0.0, p_dot_ = 0.0;
  const platform::MotionOutput* motion_out_ = nullptr;
};

}  // namespace cybercue::task
