#pragma once
// MotionSystem: the one object the tracking task calls each tick to turn
// aircraft motion into platform setpoints.
//
//   aircraft motion -> washout chain -> smooth limiter -> leg setpoints
//                                       (stroke + speed, limiter.h)
//                   [-> optional motion-system model: delay + actuator
//                       dynamics -> FK of the modelled legs]
//
// Lifecycle:
//   MotionSystem ms(chain_spec, platform_config, dt);     // validates, allocates
//   // or MotionSystem::ForCondition(cond, platform_config, dt) for Eq. (1)
//   ms.Reset();                     // engaged at neutral, running (the task's start)
//   each tick k:  const MotionOutput& out = ms.Step(motion_k);   // noexcept
// and, for a session that starts from the floor:
//   ms.Reset(Phase::kParked); ms.Engage();   // ramp: settled -> neutral, then running
//   ... ms.Park();                           // ramp: current -> neutral -> settled
// Phases: parked -> engaging -> running -> parking -> parked. During the ramps
// the washout is held at rest and ignored; the ramps are minimum-jerk
// profiles whose duration keeps every leg below engage.leg_speed.
//
// Guarantees for every tick, whatever the input (NaN included): legs within
// [leg_min, leg_max], |legs - previous legs| <= leg_speed_max * dt, legs =
// IK(pose). With the Eq. (1) chain and a roll small enough that the limiter
// never acts (the seed's task on the shipped platform), out.phi_w is bit for
// bit the spine's LtiFilter(RollWashoutTf(cond), dt) of phi.
//
// Non-copyable and non-movable (the limiter refers to the platform it owns);
// ForCondition returns a prvalue, so `MotionSystem ms = MotionSystem::ForCondition(...)`
// and member initialisation both work.
#include <array>
#include <cstdint>
#include <optional>

#include "cybercue/platform/actuator_model.h"
#include "cybercue/platform/limiter.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/washout/chain.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::platform {

enum class Phase { kParked, kEngaging, kRunning, kParking };
const char* PhaseName(Phase p);

struct MotionOutput {
  int64_t k = 0;  // ticks since Reset()
  Phase phase = Phase::kRunning;
  Pose washout_pose = Pose::Zero();  // the chain's request (0 outside running), m / rad
  Pose pose = Pose::Zero();          // pose setpoint after limiting: x,y,z m; roll,pitch,yaw rad
  Legs legs = Legs::Zero();          // leg length setpoints l1..l6, m
  Legs leg_rates = Legs::Zero();     // (legs[k] - legs[k-1]) / dt, m/s
  bool limited = false;              // the limiter changed the request this tick
  // rad: pose roll setpoint (= the washout roll unless limited), or, with the
  // motion model on, the roll of the modelled platform (FK of modelled legs).
  double phi_w = 0.0;
  // Motion-system model (equal to legs / pose when the model is off):
  Legs model_legs = Legs::Zero();  // m
  Pose model_pose = Pose::Zero();  // FK of model_legs
  bool model_fault = false;        // FK of the modelled legs failed; model_pose held
};

class MotionSystem {
 public:
  // Throws InputError (naming the source file and key) for a bad chain,
  // geometry, limiter, ramp or model parameter, or dt <= 0.
  MotionSystem(const washout::ChainSpec& chain, const PlatformConfig& platform, double dt);
  // The seed's Eq. (1) as a one-block chain (washout::Eq1ChainSpec).
  static MotionSystem ForCondition(const washout::Condition& c, const PlatformConfig& platform, double dt);
  MotionSystem(const MotionSystem&) = delete;
  MotionSystem& operator=(const MotionSystem&) = delete;

  // Back to rest: washout at rest, setpoint at neutral (kRunning) or at the
  // settled position (kParked); other phases are treated as kRunning.
  // Runs in the tick (the host calls it between its ramps and the run): no
  // allocation, no locks.
  void Reset(Phase start = Phase::kRunning) noexcept;
  // parked -> engaging. Returns false (and does nothing) in any other phase.
  // Runs in the tick: no allocation, no locks; plans the ramp once (bounded
  // work: ~33 Jacobian evaluations per segment, on this tick only).
  bool Engage() noexcept;
  // running or engaging -> parking (from the current setpoint). False otherwise.
  // Runs in the tick, like Engage(): no allocation, no locks, bounded work
  // (two segments) on this tick only.
  bool Park() noexcept;
  // The safe path: parks (current -> neutral -> settled) starting from
  // `last_good`, a setpoint that was in range (the last one published), in
  // any phase but parked; a park already under way is re-planned from there.
  // False (and nothing changes) when `last_good` is not a valid setpoint (IK
  // fails or a leg is out of range): the caller then holds it.
  // Runs in the tick: no allocation, no locks; bounded work like Park().
  bool ParkFrom(const Pose& last_good) noexcept;

  // One tick. The reference stays valid until the next Step() or Reset().
  // Runs in the tick: no allocation, no locks, no exceptions.
  const MotionOutput& Step(const washout::AircraftMotion& in) noexcept;

  Phase phase() const { return phase_; }
  const MotionOutput& output() const { return out_; }
  const StewartPlatform& platform() const { return sp_; }
  const PlatformConfig& config() const { return cfg_; }
  double dt() const { return dt_; }
  // Whether a washout input, rate or magnitude limit acted in the last Step()
  // (washout::WashoutChain::nonlinear_active): the chain's response was then
  // not its linear one. Runs in the tick: no allocation, no locks.
  bool washout_nonlinear_active() const noexcept { return chain_.nonlinear_active(); }
  // Whether the washout's planner stage has faulted (washout::PoseStage::
  // Fault(): an MPC chain's persistent fallback). Runs in the tick: no
  // allocation, no locks.
  bool washout_fault() const noexcept { return chain_.stage_fault(); }
  // The planner stage's fallback ticks since the last Reset() (0 for a
  // chain of channels).
  std::uint64_t washout_fallbacks() const noexcept { return chain_.stage_fallbacks(); }
  // Ticks where the limiter's final gate held the setpoint (expected 0).
  int64_t gate_holds() const { return limiter_.gate_holds(); }

 private:
  struct Segment {
    Pose from, to;
    int64_t ticks = 1;
  };
  Segment MakeSegment(const Pose& from, const Pose& to) const noexcept;
  void Finish(const Legs& prev_legs) noexcept;

  PlatformConfig cfg_;
  double dt_;
  StewartPlatform sp_;
  washout::WashoutChain chain_;
  SetpointLimiter limiter_;
  std::optional<ActuatorModel> model_;
  Phase phase_ = Phase::kRunning;
  std::array<Segment, 2> ramp_{};
  int ramp_segments_ = 0, ramp_seg_ = 0;
  int64_t ramp_tick_ = 0;
  MotionOutput out_;
};

}  // namespace cybercue::platform
