#include "cybercue/task/roll_tracking_task.h"

#include <cmath>

namespace cybercue::task {

int64_t TaskParams::ticks() const { return std::llround(duration / dt); }
int64_t TaskParams::window_ticks() const { return std::llround(window / dt); }

aircraft::AircraftParams TaskParams::AircraftParamsFor() const {
  aircraft::AircraftParams a;
  a.tf = aircraft_tf;
  a.stick_gain = stick_gain;
  a.input_disturbance = aircraft::PreshapeDisturbance(disturbance, aircraft_tf);
  a.integrator = integrator;
  a.dt = dt;
  return a;
}

RollTrackingTask::RollTrackingTask(const TaskParams& params, const washout::Condition& condition,
                                   const MotionSetup& motion)
    : params_(params),
      condition_(condition),
      aircraft_(params.AircraftParamsFor()),
      motion_(motion.chain ? platform::MotionSystem(*motion.chain, motion.platform, params.dt)
                           : platform::MotionSystem::ForCondition(condition, motion.platform, params.dt)) {
  Reset();
}

void RollTrackingTask::Reset() noexcept {
  aircraft_.Reset();
  motion_.Reset(platform::Phase::kRunning);
  obs_ = {};
  Observe();
}

void RollTrackingTask::Observe() noexcept {
  const int64_t k = aircraft_.tick();
  const double t = aircraft::TickTime(k, params_.dt);
  obs_.k = k;
  obs_.t = t;
  obs_.ft = params_.target.Value(t);
  obs_.fd = params_.disturbance.Value(t);
  obs_.phi = aircraft_.roll();
  obs_.e = obs_.ft - obs_.phi;
  p_ = aircraft_.roll_rate();
  p_dot_ = aircraft_.roll_accel();
  washout::AircraftMotion m;
  m.phi = obs_.phi;
  m.p = p_;
  m.p_dot = p_dot_;
  motion_out_ = &motion_.Step(m);
  obs_.phi_w = motion_out_->phi_w;
}

RunRow RollTrackingTask::Row(double u) const noexcept {
  RunRow r;
  r.k = obs_.k;
  r.t = obs_.t;
  r.ft = obs_.ft;
  r.fd = obs_.fd;
  r.phi = obs_.phi;
  r.e = obs_.e;
  r.phi_w = obs_.phi_w;
  r.u = u;
  r.p = p_;
  r.p_dot = p_dot_;
  for (int i = 0; i < 6; ++i) {
    r.pose[i] = motion_out_->pose[i];
    r.legs[i] = motion_out_->legs[i];
  }
  r.limited = motion_out_->limited;
  r.phase = motion_out_->phase;
  return r;
}

void RollTrackingTask::Step(double u) noexcept {
  aircraft_.Step(u);
  Observe();
}

}  // namespace cybercue::task
