#pragma once
// The host's state machine (private to src/host; the states and their rules
// are host_loop.h's). One object per RunHost call, built before the loop; its
// Tick() is the loop's whole 100 Hz tick.
//
// Lifecycle transitions, one function each (ros2_control's on_configure /
// on_activate / on_deactivate / on_error / on_cleanup), the only places the
// state changes:
//   Configure()     before the loop: the settled position, the stick reset
//   OnEngage()      parked   -> engaging (no platform: straight to running)
//   OnActivate()    engaging -> running: the task back to rest at tick 0
//   OnPark()        engaging/running -> parking (end of run, signal, abort,
//                   bad motion input): the park ramp from the last setpoint
//   OnFault()       any moving state -> fault (safe park from the last good
//                   setpoint) or faulted (nothing to park, or no ramp)
//   OnRampFailed()  parking/fault -> faulted: the safe path itself failed
//   OnSettled()     parking -> parked, fault -> faulted: the loop ends
// Each tick runs one state function (TickEngaging, TickRunningTask,
// TickRunningMotion, TickParking) between BeginTick() and EndTick().
#include <atomic>
#include <cstdint>

#include "cybercue/cueing/simulator_cue.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/stick_guard.h"
#include "cybercue/task/roll_tracking_task.h"
#include "host_receivers.h"
#include "host_writer.h"

namespace cybercue::host::detail {

// What the machine runs on; every object outlives it.
struct MachineParts {
  const HostParams& p;
  const HostIo& io;
  task::RollTrackingTask& task;
  platform::MotionSystem& motion;  // the task's, or the live motion's chain
  cueing::SimulatorCue* sim_cue;   // --motion only
  task::StickSource& stick;
  const rt::LiveStick& live_stick;
  const StickLock& lock;      // the stick receiver's
  MotionReceiver* motion_rx;  // --motion only
  Writer& writer;
  HostResult& res;  // rows and motion_rows (reserved) grow in the tick
  double dt;        // s, the tick
};

class HostMachine {
 public:
  explicit HostMachine(const MachineParts& parts);

  // on_configure, then the first transition (OnEngage). Before the loop.
  void Configure() noexcept;
  // One loop tick; false: the last tick (parked or latched, bases done).
  // Runs in the tick: no allocation, no locks, no blocking (with the fast
  // clock only, it may wait for room in the writer's queue).
  bool Tick(const rt::TickInfo& ti) noexcept;
  // The run's outcome into `res` (after the loop).
  void Result(HostResult& res) const;
  bool motion_started() const { return m_.started; }

 private:
  // ---- Transitions (run in the tick: bounded work, no allocation). ----
  void OnEngage() noexcept;
  void OnActivate() noexcept;
  void OnPark() noexcept;
  void OnStop(int stop) noexcept;  // a signal or an abort: OnPark, remembered
  void OnFault(FaultCode f, int64_t tick) noexcept;
  void OnRampFailed(int64_t tick) noexcept;
  void OnSettled() noexcept;

  // ---- The tick's parts (each runs in the tick: no allocation, no locks). ----
  void BeginTick(const rt::TickInfo& ti) noexcept;
  void LoopFaults(const rt::TickInfo& ti) noexcept;
  void StickLockStatus(const rt::TickInfo& ti) noexcept;
  void TickEngaging(const rt::TickInfo& ti) noexcept;
  void TickRunningTask(const rt::TickInfo& ti) noexcept;
  void LiveStickStatus(const rt::TickInfo& ti) noexcept;
  void TickRunningMotion(const rt::TickInfo& ti) noexcept;
  void ReadLiveMotion(const rt::TickInfo& ti) noexcept;
  void WaitForMotion(const rt::TickInfo& ti) noexcept;
  bool MotionInput(const rt::TickInfo& ti, double u[6]) noexcept;
  void StepMotionRow(const rt::TickInfo& ti, const double u[6]) noexcept;
  washout::AircraftMotion ChainInput(const double u[6], int64_t i, bool last_row) noexcept;
  void RecordMotionRow(bool last_row) noexcept;
  void TickParking(const rt::TickInfo& ti) noexcept;
  bool EndTick(const rt::TickInfo& ti) noexcept;
  void CheckRampSetpoint(const rt::TickInfo& ti) noexcept;

  // ---- Setpoint helpers (run in the tick). ----
  void TakeMotion(const platform::MotionOutput& out) noexcept;
  void HoldLast() noexcept;
  void KeepAsLast(const task::RunRow& row) noexcept;
  void ParkFromLast() noexcept;
  void RampFaults(int64_t tick) noexcept;
  bool SetpointOk(const task::RunRow& r) const noexcept;
  bool CheckRow(const task::RunRow& row, const InjectedFaults& injected, int64_t tick) noexcept;

  const HostParams& p_;
  const HostIo& io_;
  task::RollTrackingTask& task_;
  platform::MotionSystem& motion_;
  cueing::SimulatorCue* sim_cue_;
  task::StickSource& stick_;
  const rt::LiveStick& live_stick_;
  const StickLock& lock_;
  MotionReceiver* motion_rx_;
  Writer& writer_;
  HostResult& res_;
  const double dt_;
  const bool platform_on_;
  const bool live_motion_;
  const platform::StewartGeometry& geo_;
  const double max_step_;  // m, the largest leg step a setpoint may make in one tick
  const int64_t fast_wait_ns_, stick_loss_ns_, second_stick_ns_, publish_error_ns_, stale_ns_;
  const int32_t platform_bits_;

  // The state machine.
  HostState state_ = HostState::kParked;
  FaultCode fault_ = FaultCode::kNone;
  int64_t fault_tick_ = -1;
  int64_t run_k_ = 0;
  bool interrupted_ = false;
  int stop_value_ = 0;
  // The loop's own fault counters.
  int64_t dropped_ = 0;
  int64_t limited_ticks_ = 0;      // run ticks whose setpoint the limiter changed
  int64_t washout_fallbacks_ = 0;  // the planner stage's fallbacks over the run
  int64_t writer_waits_ = 0;       // fast clock: ticks that waited for room in the writer's queue
  int consecutive_overruns_ = 0;
  int ramp_stall_ = 0;
  int64_t stale_since_ns_ = -1;
  int64_t seen_foreign_ = 0;
  int64_t gate_holds_;
  double sum_e2_ = 0.0;
  // The last setpoint that passed the final check (and was published):
  // where the safe park starts.
  platform::Pose last_pose_ = platform::Pose::Zero();
  platform::Legs last_legs_ = platform::Legs::Zero();
  bool have_last_ = false;

  // --motion: the tick's view of the live stream, and the one-tick pipeline
  // of the chain's input. Run row i is stepped on the tick that took input
  // i + 1: the angular acceleration is the central difference of the rates
  // (one-sided at the first and the last row), as `cue` computes it.
  struct LiveMotion {
    int64_t seen_count = 0, seen_rejected = 0;
    int64_t fresh_ns = -1, stale_since_ns = -1, wait_start_ns = -1;
    bool started = false;
    double held[6] = {0, 0, -kGravity, 0, 0, 0};  // the last valid sample (total)
    double weight = 0.0;                          // 1: the live motion, 0: neutral (the fade)
    int64_t inputs = 0;                           // inputs taken since the first valid sample
    double prev[6] = {}, cur[6] = {};             // inputs i - 1 and i (total)
    bool cur_stale = false;
    double att[3] = {0, 0, 0};  // phi theta psi of row i - 1, integrated as cue does
  } m_;
  const int64_t m_stale_ns_, m_loss_ns_, m_wait_ns_;
  const double m_fade_step_;

  // This tick's record and flags (BeginTick resets them).
  TickRecord rec_;
  int32_t status_ = 0;
  bool base_ready_ = true, base_done_ = true;
  bool last_tick_ = false, row_ok_ = true, run_tick_ = false;
};

}  // namespace cybercue::host::detail
