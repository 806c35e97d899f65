#include "cybercue/platform/motion_system.h"

#include <algorithm>
#include <cmath>

#include "cybercue/error.h"

namespace cybercue::platform {
namespace {

// Minimum-jerk profile on [0, 1]; peak slope 1.875 at tau = 0.5.
double MinJerk(double tau) { return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau)); }
constexpr double kMinJerkPeakSlope = 1.875;
constexpr double kRampSafety = 1.1;  // margin over the sampled peak leg speed
constexpr int kRampSamples = 32;

PlatformConfig Validated(const PlatformConfig& c) {
  ValidatePlatformConfig(c);
  return c;
}

}  // namespace

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kParked:
      return "parked";
    case Phase::kEngaging:
      return "engaging";
    case Phase::kRunning:
      return "running";
    case Phase::kParking:
      return "parking";
  }
  return "?";
}

MotionSystem::MotionSystem(const washout::ChainSpec& chain, const PlatformConfig& platform, double dt)
    : cfg_(Validated(platform)), dt_(dt), sp_(cfg_.geometry), chain_(chain, dt), limiter_(sp_, cfg_.limiter, dt) {
  if (cfg_.motion_model.enabled) model_.emplace(cfg_.motion_model, dt);
  Reset();
}

MotionSystem MotionSystem::ForCondition(const washout::Condition& c, const PlatformConfig& platform, double dt) {
  return MotionSystem(washout::Eq1ChainSpec(c), platform, dt);
}

void MotionSystem::Reset(Phase start) noexcept {
  phase_ = start == Phase::kParked ? Phase::kParked : Phase::kRunning;
  chain_.Reset();
  const Pose at = phase_ == Phase::kParked ? sp_.park_pose() : Pose::Zero();
  limiter_.Reset(at);
  ramp_segments_ = ramp_seg_ = 0;
  ramp_tick_ = 0;
  out_ = {};
  out_.k = -1;  // the first Step() is tick 0
  out_.phase = phase_;
  out_.pose = at;
  out_.legs = limiter_.current().legs;
  out_.model_legs = out_.legs;
  out_.model_pose = at;
  out_.phi_w = at[washout::kRoll];
  if (model_) model_->Reset(out_.legs);
}

MotionSystem::Segment MotionSystem::MakeSegment(const Pose& from, const Pose& to) const noexcept {
  // Peak of |J(q(s)) (to - from)|_inf along the straight path, sampled.
  const Pose d = to - from;
  double peak = 0.0;
  for (int i = 0; i <= kRampSamples; ++i) {
    const Pose q = from + (static_cast<double>(i) / kRampSamples) * d;
    peak = std::max(peak, (sp_.JacobianAt(q) * d).cwiseAbs().maxCoeff());
  }
  const double t = std::max(cfg_.ramp.min_duration_s, kRampSafety * kMinJerkPeakSlope * peak / cfg_.ramp.leg_speed);
  Segment s{from, to, std::max<int64_t>(1, static_cast<int64_t>(std::ceil(t / dt_)))};
  return s;
}

bool MotionSystem::Engage() noexcept {
  if (phase_ != Phase::kParked) return false;
  ramp_[0] = MakeSegment(limiter_.current().pose, Pose::Zero());
  ramp_segments_ = 1;
  ramp_seg_ = 0;
  ramp_tick_ = 0;
  phase_ = Phase::kEngaging;
  return true;
}

bool MotionSystem::Park() noexcept {
  if (phase_ != Phase::kRunning && phase_ != Phase::kEngaging) return false;
  const Pose here = limiter_.current().pose;
  ramp_segments_ = 0;
  if (here.cwiseAbs().maxCoeff() > 0.0) ramp_[ramp_segments_++] = MakeSegment(here, Pose::Zero());
  ramp_[ramp_segments_++] = MakeSegment(Pose::Zero(), sp_.park_pose());
  ramp_seg_ = 0;
  ramp_tick_ = 0;
  phase_ = Phase::kParking;
  chain_.Reset();
  return true;
}

bool MotionSystem::ParkFrom(const Pose& last_good) noexcept {
  if (phase_ == Phase::kParked) return false;
  if (!last_good.allFinite()) return false;
  const Legs legs = sp_.InverseKinematics(last_good);
  if (!legs.allFinite() || !sp_.InRange(legs)) return false;
  limiter_.Reset(last_good);
  phase_ = Phase::kRunning;  // Park() plans from the limiter's current setpoint
  return Park();
}

const MotionOutput& MotionSystem::Step(const washout::AircraftMotion& in) noexcept {
  const Legs prev_legs = out_.legs;
  ++out_.k;
  out_.limited = false;
  out_.washout_pose.setZero();
  switch (phase_) {
    case Phase::kParked:
      (void)limiter_.Follow(limiter_.current().pose);
      break;
    case Phase::kRunning: {
      out_.washout_pose = chain_.Step(in);
      const auto& s = limiter_.Step(out_.washout_pose);
      out_.limited = s.limited;
      break;
    }
    case Phase::kEngaging:
    case Phase::kParking: {
      const Segment& seg = ramp_[static_cast<size_t>(ramp_seg_)];
      ++ramp_tick_;
      const double tau = std::min(1.0, static_cast<double>(ramp_tick_) / static_cast<double>(seg.ticks));
      const Pose q = ramp_tick_ >= seg.ticks ? seg.to : Pose(seg.from + MinJerk(tau) * (seg.to - seg.from));
      if (!limiter_.Follow(q)) {
        out_.limited = true;  // gate held: do not advance the ramp
        --ramp_tick_;
      } else if (ramp_tick_ >= seg.ticks) {
        ramp_tick_ = 0;
        if (++ramp_seg_ >= ramp_segments_) {
          ramp_segments_ = 0;
          if (phase_ == Phase::kEngaging) {
            phase_ = Phase::kRunning;
            chain_.Reset();
          } else {
            phase_ = Phase::kParked;
          }
        }
      }
      break;
    }
  }
  Finish(prev_legs);
  return out_;
}

void MotionSystem::Finish(const Legs& prev_legs) noexcept {
  const auto& s = limiter_.current();
  out_.phase = phase_;
  out_.pose = s.pose;
  out_.legs = s.legs;
  out_.leg_rates = (s.legs - prev_legs) / dt_;
  if (model_) {
    out_.model_legs = model_->Step(s.legs);
    const FkResult fk = sp_.ForwardKinematics(out_.model_legs, out_.model_pose);
    out_.model_fault = !fk.ok();
    if (fk.ok()) out_.model_pose = fk.pose;
    out_.phi_w = out_.model_pose[washout::kRoll];
  } else {
    out_.model_legs = s.legs;
    out_.model_pose = s.pose;
    out_.model_fault = false;
    out_.phi_w = s.pose[washout::kRoll];
  }
}

}  // namespace cybercue::platform
