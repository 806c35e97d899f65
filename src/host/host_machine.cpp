// The host's state machine (host_machine.h): one function per lifecycle
// transition, one per state's tick, and the final check of every setpoint.
#include "host_machine.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cybercue/host/platform_outputs.h"
#include "cybercue/transport/messages.h"
#include "cybercue/units.h"

namespace cybercue::host::detail {
namespace {

namespace st = transport::status;
// Slack of the final setpoint check: the limiter's own gate is exact, this
// only absorbs the rounding of |a - b| <= v dt.
constexpr double kLegTol = 1e-12;                   // m
constexpr double kSpeedRelTol = 1e-9;               // relative
constexpr double kMaxAngle = std::numbers::pi / 2;  // rad, see SetpointOk
constexpr double kIkTol = 1e-9;                     // m, legs against IK(pose)
// A park ramp whose final gate holds this many ticks in a row cannot go on:
// the setpoint is held and the fault latched.
constexpr int kRampStallTicks = 10;
const double kNeutral[6] = {0, 0, -kGravity, 0, 0, 0};  // level flight, total convention

int64_t Ns(double s) { return std::llround(s * 1e9); }

// Every value of a run row is finite. Runs in the tick: no allocation.
bool Finite(const task::RunRow& r) noexcept {
  if (!(std::isfinite(r.ft) && std::isfinite(r.fd) && std::isfinite(r.phi) && std::isfinite(r.e) &&
        std::isfinite(r.phi_w) && std::isfinite(r.u) && std::isfinite(r.p) && std::isfinite(r.p_dot)))
    return false;
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(r.pose[i]) || !std::isfinite(r.legs[i])) return false;
  return true;
}

// Euler angle rates (phi theta psi)' of body rates w[3..5] (p q r, rad/s) at
// roll ph and pitch tt (rad). Runs in the tick.
void EulerRates(const double* w, double ph, double tt, double out[3]) noexcept {
  const double sp = std::sin(ph), cp = std::cos(ph), ct = std::cos(tt), tn = std::tan(tt);
  out[0] = w[3] + (w[4] * sp + w[5] * cp) * tn;
  out[1] = w[4] * cp - w[5] * sp;
  out[2] = (w[4] * sp + w[5] * cp) / ct;
}

// The platform outputs' tick: the published setpoint to the bases and rigs,
// their feedback into the record (the log); returns a new platform fault.
// Runs in the tick: no allocation, no locks, no blocking.
FaultCode PlatformTick(PlatformOutputs& out, TickRecord& rec, const rt::TickInfo& ti, HostState state) noexcept {
  const FaultCode f =
      out.Tick(ti.wake_ns, rec.utime, ti.k, state, rec.row.pose, rec.row.legs, rec.has_state || rec.has_motion);
  rec.n_base = out.feedback_count();
  for (int i = 0; i < rec.n_base; ++i) rec.base[i] = out.feedback(i);
  return f;
}

}  // namespace

HostMachine::HostMachine(const MachineParts& m)
    : p_(m.p),
      io_(m.io),
      task_(m.task),
      motion_(m.motion),
      sim_cue_(m.sim_cue),
      stick_(m.stick),
      live_stick_(m.live_stick),
      lock_(m.lock),
      motion_rx_(m.motion_rx),
      writer_(m.writer),
      res_(m.res),
      dt_(m.dt),
      platform_on_(m.p.platform_on),
      live_motion_(m.io.motion != nullptr),
      geo_(m.motion.platform().geometry()),
      max_step_(geo_.leg_speed_max * m.dt * (1.0 + kSpeedRelTol) + kLegTol),
      fast_wait_ns_(m.p.fast_clock ? Ns(m.p.fast_clock_writer_wait_s) : 0),
      stick_loss_ns_(Ns(m.p.stick_guard.fade_time + m.p.stick_loss_s)),
      second_stick_ns_(Ns(m.p.second_stick_s)),
      publish_error_ns_(Ns(m.p.publish_error_s)),
      stale_ns_(Ns(m.p.stick_guard.stale_timeout)),
      platform_bits_(m.p.platform_on ? 0 : st::kNoPlatform),
      gate_holds_(m.motion.gate_holds()),
      m_stale_ns_(Ns(m.p.motion.stale_timeout)),
      m_loss_ns_(Ns(m.p.motion.fade_time + m.p.motion.loss_s)),
      m_wait_ns_(Ns(m.p.motion.wait_s)),
      m_fade_step_(m.p.motion.fade_time > 0.0 ? m.dt / m.p.motion.fade_time : 1.0) {}

// ---- Transitions. ----

// Engage from the settled position. The run itself starts with task.Reset()
// (neutral, washout at rest), exactly as replay and simulate start, so the
// run's rows equal theirs to the last bit.
// Before the loop.
void HostMachine::Configure() noexcept {
  if (platform_on_) {
    motion_.Reset(platform::Phase::kParked);
    last_pose_ = motion_.output().pose;
    last_legs_ = motion_.output().legs;
    have_last_ = true;
  }
  stick_.Reset();
  OnEngage();
}

// Before the loop.
void HostMachine::OnEngage() noexcept {
  if (platform_on_) {
    motion_.Engage();
    state_ = HostState::kEngaging;
  } else {
    OnActivate();
  }
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::OnActivate() noexcept {
  state_ = HostState::kRunning;
  task_.Reset();  // noexcept, no allocation: back to rest at tick 0
}

// The normal park (end of run, signal, abort), from the last published
// setpoint: the task has already computed the next one, which was never
// published, and a ramp from there could step twice the leg speed.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::OnPark() noexcept {
  state_ = HostState::kParking;
  if (platform_on_) ParkFromLast();
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::OnStop(int stop) noexcept {
  interrupted_ = true;
  stop_value_ = stop;
  OnPark();
}

// The first fault is latched and reported; the safe park starts from the
// last good setpoint.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::OnFault(FaultCode f, int64_t tick) noexcept {
  if (fault_ == FaultCode::kNone) {
    fault_ = f;
    fault_tick_ = tick;
  }
  if (state_ == HostState::kFault || state_ == HostState::kFaulted) return;
  if (!platform_on_) {
    state_ = HostState::kFaulted;
    return;
  }
  if (motion_.phase() == platform::Phase::kParked || !have_last_) {
    state_ = HostState::kFaulted;
    return;
  }
  if (motion_.ParkFrom(last_pose_)) {
    state_ = HostState::kFault;
  } else {
    state_ = HostState::kFaulted;  // the ramp cannot be planned: hold and latch
    if (fault_ == FaultCode::kNone) fault_ = FaultCode::kParkRamp;
  }
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::OnRampFailed(int64_t tick) noexcept {
  row_ok_ = false;
  state_ = HostState::kFaulted;  // the safe path itself failed: hold and latch
  OnFault(FaultCode::kParkRamp, tick);
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::OnSettled() noexcept {
  state_ = state_ == HostState::kFault ? HostState::kFaulted : HostState::kParked;
}

// ---- Setpoint helpers. ----

// Copies a ramp's setpoint into the record.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::TakeMotion(const platform::MotionOutput& out) noexcept {
  for (int i = 0; i < 6; ++i) {
    rec_.row.pose[i] = out.pose[i];
    rec_.row.legs[i] = out.legs[i];
  }
  rec_.row.limited = out.limited;
}

// Holds the last good setpoint in the record.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::HoldLast() noexcept {
  for (int i = 0; i < 6; ++i) {
    rec_.row.pose[i] = last_pose_[i];
    rec_.row.legs[i] = last_legs_[i];
  }
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::KeepAsLast(const task::RunRow& row) noexcept {
  for (int i = 0; i < 6; ++i) {
    last_pose_[i] = row.pose[i];
    last_legs_[i] = row.legs[i];
  }
  have_last_ = true;
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::ParkFromLast() noexcept {
  if (!have_last_ || !motion_.ParkFrom(last_pose_)) OnFault(FaultCode::kParkRamp, -1);
}

// Injected motion faults on a ramp tick.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::RampFaults(int64_t tick) noexcept {
  if (!io_.inject) return;
  InjectedFaults f;
  io_.inject(io_.inject_ctx, state_, tick, -1, rec_.row, f);
  if (f.gate_hold) OnFault(FaultCode::kLimiterGate, tick);
  if (f.kinematics) OnFault(FaultCode::kKinematics, tick);
}

// The final check of a setpoint about to be published. Besides stroke and
// speed, the pose itself must be one a hexapod can hold (angles within +-90
// deg, offsets within a leg length): legs of a wildly wrapped rotation can be
// in range while the pose is meaningless, and no park ramp could start from
// it. And legs = IK(pose), the limiter's guarantee, so the safe park starts
// where the legs are.
// Runs in the tick: no allocation, no locks, no blocking.
bool HostMachine::SetpointOk(const task::RunRow& r) const noexcept {
  platform::Pose q;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(r.pose[i]) || std::abs(r.pose[i]) > (i < 3 ? geo_.leg_max : kMaxAngle)) return false;
    q[i] = r.pose[i];
  }
  const platform::Legs ik = motion_.platform().InverseKinematics(q);
  for (int i = 0; i < 6; ++i) {
    const double l = r.legs[i];
    if (!std::isfinite(l) || !(std::abs(l - ik[i]) <= kIkTol)) return false;
    if (!(l >= geo_.leg_min && l <= geo_.leg_max)) return false;  // exact, as the limiter and ParkFrom
    if (have_last_ && std::abs(l - last_legs_[i]) > max_step_) return false;
  }
  return true;
}

// The checks of a run tick's row, the same for the roll task and live
// motion: a good row becomes the last good setpoint; a non-finite row, a
// setpoint that fails its check, a limiter gate hold, a kinematics failure
// and a faulted washout planner (an MPC chain's persistent fallback) each
// fault with their own code. Returns whether the row is good.
// Runs in the tick: no allocation, no locks, no blocking.
bool HostMachine::CheckRow(const task::RunRow& row, const InjectedFaults& injected, int64_t tick) noexcept {
  const bool finite = Finite(row);
  const bool ok = finite && (!platform_on_ || SetpointOk(row));
  if (row.limited) ++limited_ticks_;
  // Read on every run tick: a park resets the chain and its counters.
  washout_fallbacks_ = static_cast<int64_t>(motion_.washout_fallbacks());
  if (ok && platform_on_) KeepAsLast(row);
  const int64_t holds = motion_.gate_holds();
  if (!finite) {
    OnFault(FaultCode::kTaskNonFinite, tick);
  } else if (!ok) {
    OnFault(FaultCode::kSetpointRange, tick);
  } else if (holds != gate_holds_ || injected.gate_hold) {
    gate_holds_ = holds;
    OnFault(FaultCode::kLimiterGate, tick);
  } else if (motion_.output().model_fault || injected.kinematics) {
    OnFault(FaultCode::kKinematics, tick);
  } else if (motion_.washout_fault()) {
    // The row is still good (the planner's shifted plan, limited): it is kept
    // and the safe park starts from it.
    OnFault(FaultCode::kWashoutPlanner, tick);
  }
  return ok;
}

// ---- The tick. ----

// Runs in the tick: no allocation, no locks, no blocking (the fast clock's
// full-queue wait excepted, EndTick).
bool HostMachine::Tick(const rt::TickInfo& ti) noexcept {
  base_ready_ = !io_.platform || io_.platform->ready();
  base_done_ = !io_.platform || io_.platform->done(ti.wake_ns);
  const int stop = io_.stop ? io_.stop->load(std::memory_order_relaxed) : 0;
  if (stop != 0 && (state_ == HostState::kEngaging || state_ == HostState::kRunning)) OnStop(stop);
  BeginTick(ti);
  if (state_ == HostState::kEngaging) {
    TickEngaging(ti);
  } else if (state_ == HostState::kRunning && live_motion_) {
    TickRunningMotion(ti);
  } else if (state_ == HostState::kRunning) {
    TickRunningTask(ti);
  } else if (state_ == HostState::kParking || state_ == HostState::kFault) {
    TickParking(ti);
  }
  return EndTick(ti);
}

// A fresh record, then the faults of the loop itself, in any moving state.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::BeginTick(const rt::TickInfo& ti) noexcept {
  rec_ = TickRecord{};
  rec_.seq = ti.k;
  rec_.utime = rt::RealtimeUs();
  rec_.wake_ns = ti.wake_ns;
  rec_.prev_overrun = ti.prev_overrun;
  rec_.wake_latency_ns = ti.wake_ns - ti.deadline_ns;
  rec_.prev_step_ns = ti.prev_step_ns;
  status_ = platform_bits_ | (ti.prev_overrun ? st::kOverrun : 0);
  LoopFaults(ti);
  last_tick_ = false;
  row_ok_ = true;
  run_tick_ = false;
}

// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::LoopFaults(const rt::TickInfo& ti) noexcept {
  consecutive_overruns_ = ti.prev_overrun ? consecutive_overruns_ + 1 : 0;
  if (consecutive_overruns_ >= p_.overrun_fault_count) OnFault(FaultCode::kOverruns, ti.k);
  const int64_t err_since = writer_.error_since_ns();
  if (err_since >= 0 && ti.wake_ns - err_since > publish_error_ns_) OnFault(FaultCode::kPublish, ti.k);
  if (dropped_ > 0) OnFault(FaultCode::kWriterQueue, ti.k);
  if (io_.live_stick) StickLockStatus(ti);
}

// The stick receiver's rejections: a foreign stream (status bit; the fault
// second_stick once it persists) and a FLAG_INVALID stick (status bit).
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::StickLockStatus(const rt::TickInfo& ti) noexcept {
  const int64_t foreign = lock_.foreign.load(std::memory_order_relaxed);
  if (foreign != seen_foreign_) {
    status_ |= st::kStickForeign;
    seen_foreign_ = foreign;
  }
  const int64_t last = lock_.foreign_last_ns.load(std::memory_order_acquire);
  const int64_t start = lock_.foreign_run_start_ns.load(std::memory_order_relaxed);
  if (last >= 0 && start >= 0 && ti.wake_ns - last <= kForeignGapNs && last - start >= second_stick_ns_ && foreign > 1)
    OnFault(FaultCode::kSecondStick, ti.k);
  const int64_t inv = lock_.invalid_last_ns.load(std::memory_order_acquire);
  if (inv >= 0 && ti.wake_ns - inv <= stale_ns_) status_ |= st::kStickInvalid;
}

// engaging: the engage ramp, then neutral held until every base reports
// ENGAGED.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::TickEngaging(const rt::TickInfo& ti) noexcept {
  const bool ramp = motion_.phase() == platform::Phase::kEngaging;
  if (ramp) {
    TakeMotion(motion_.Step(washout::AircraftMotion{}));
    status_ |= st::kEngaging;
    RampFaults(ti.k);
  }
  if (motion_.phase() == platform::Phase::kRunning && !base_ready_) {
    if (!ramp) HoldLast();  // at neutral until every base reports ENGAGED
    status_ |= st::kEngaging;
  } else if (motion_.phase() == platform::Phase::kRunning) {
    OnActivate();
  }
}

// running, the roll task: stick -> task row -> checks; the row is published
// (state and setpoints) only when it passed them.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::TickRunningTask(const rt::TickInfo& ti) noexcept {
  const double u = stick_.Next(task_.observation());
  rec_.row = task_.Row(u);
  InjectedFaults injected;
  if (io_.inject) io_.inject(io_.inject_ctx, state_, ti.k, run_k_, rec_.row, injected);
  run_tick_ = true;
  status_ |= st::kRunning | (rec_.row.limited ? st::kLimited : 0);
  if (io_.live_stick) LiveStickStatus(ti);
  // The row's setpoint is checked first: when it is good it is this tick's
  // published setpoint, and any fault found below parks from it.
  row_ok_ = CheckRow(rec_.row, injected, ti.k);
  // A row that failed its checks is not part of the run: the CSV, the state
  // messages and the log end with the last good tick.
  rec_.has_state = row_ok_;
  if (row_ok_) {
    if (res_.rows.capacity() > res_.rows.size()) res_.rows.push_back(rec_.row);
    sum_e2_ += rec_.row.e * rec_.row.e;
    ++run_k_;
  }
  if (state_ == HostState::kRunning) {
    task_.Step(u);
    if (task_.failed()) {
      OnFault(FaultCode::kIntegrator, ti.k);
    } else if (run_k_ >= p_.run_ticks) {
      OnPark();
    }
  }
  if (!platform_on_)
    for (int i = 0; i < 6; ++i) rec_.row.pose[i] = rec_.row.legs[i] = 0.0;
}

// The live stick's guard this tick: stale/rejected bits, the fresh sample's
// stamps for the latency report, and the fault stick_lost.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::LiveStickStatus(const rt::TickInfo& ti) noexcept {
  const auto& g = live_stick_.guard();
  if (g.stale()) {
    status_ |= st::kStickStale;
    if (stale_since_ns_ < 0) stale_since_ns_ = ti.wake_ns;
  } else {
    stale_since_ns_ = -1;
  }
  if (g.rejected_now()) status_ |= st::kStickRejected;
  if (g.last_arrival_ns() >= 0) {  // a fresh valid sample, first used now
    rec_.stick_utime = g.last_utime();
    rec_.stick_arrival_ns = g.last_arrival_ns();
  }
  if (stale_since_ns_ >= 0 && ti.wake_ns - stale_since_ns_ >= stick_loss_ns_ && p_.stick_loss == StickLossAction::kPark)
    OnFault(FaultCode::kStickLost, ti.k);
}

// running, live motion: the latest sample (faded while stale) enters the
// one-tick pipeline; the run starts at the first valid sample.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::TickRunningMotion(const rt::TickInfo& ti) noexcept {
  status_ |= st::kRunning;
  ReadLiveMotion(ti);
  if (!m_.started && m_.seen_count > 0) {
    m_.started = true;  // the run starts at the first valid sample, at rest
    m_.weight = 1.0;
    motion_.Reset();
    sim_cue_->Reset();
  }
  if (!m_.started) {
    WaitForMotion(ti);
    return;
  }
  double u[6];
  const bool stale = MotionInput(ti, u);
  if (m_.inputs == 0) {
    if (platform_on_) HoldLast();  // row 0 is stepped when input 1 is known
  } else {
    StepMotionRow(ti, u);
  }
  for (int k = 0; k < 6; ++k) {
    m_.prev[k] = m_.cur[k];
    m_.cur[k] = u[k];
  }
  m_.cur_stale = stale;
  ++m_.inputs;
}

// The receiver's newest valid sample and its rejections.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::ReadLiveMotion(const rt::TickInfo& ti) noexcept {
  rt::MotionSlotSample got;
  if (motion_rx_->slot().Read(got) && got.count != m_.seen_count) {
    m_.seen_count = got.count;
    for (int i = 0; i < 6; ++i) m_.held[i] = got.m[i];
    m_.fresh_ns = ti.wake_ns;
  }
  const int64_t rejected = motion_rx_->rejected();
  if (rejected != m_.seen_rejected) {
    status_ |= st::kMotionRejected;
    m_.seen_rejected = rejected;
  }
  if (m_.wait_start_ns < 0) m_.wait_start_ns = ti.wake_ns;
}

// Waiting for the first valid sample: the neutral setpoint is held, nothing
// is logged as run; only packets of an unknown version park (bad input), no
// sample within the wait is motion_lost.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::WaitForMotion(const rt::TickInfo& ti) noexcept {
  status_ |= st::kMotionStale;
  if (motion_rx_->bad_version() != 0) {
    OnPark();
  } else if (ti.wake_ns - m_.wait_start_ns >= m_wait_ns_) {
    OnFault(FaultCode::kMotionLost, ti.k);
  }
  if (platform_on_) HoldLast();
}

// This tick's input u: the latest sample, faded toward neutral while the
// stream is stale and back when it returns. Returns whether it is stale.
// Runs in the tick: no allocation, no locks, no blocking.
bool HostMachine::MotionInput(const rt::TickInfo& ti, double u[6]) noexcept {
  const bool stale = ti.wake_ns - m_.fresh_ns > m_stale_ns_;
  if (stale) {
    status_ |= st::kMotionStale;
    if (m_.stale_since_ns < 0) m_.stale_since_ns = ti.wake_ns;
    m_.weight = std::max(0.0, m_.weight - m_fade_step_);
    if (ti.wake_ns - m_.stale_since_ns >= m_loss_ns_) OnFault(FaultCode::kMotionLost, ti.k);
  } else {
    m_.stale_since_ns = -1;
    m_.weight = std::min(1.0, m_.weight + m_fade_step_);
  }
  for (int i = 0; i < 6; ++i)
    u[i] = m_.weight == 1.0 ? m_.held[i] : m_.weight * m_.held[i] + (1.0 - m_.weight) * kNeutral[i];
  return stale;
}

// Row i = inputs - 1 of a --motion run: input cur, its neighbours prev and
// u, through the chain; checked as a task row is.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::StepMotionRow(const rt::TickInfo& ti, const double u[6]) noexcept {
  const int64_t i = m_.inputs - 1;
  const bool last_row = run_k_ + 1 >= p_.run_ticks;
  TakeMotion(motion_.Step(ChainInput(u, i, last_row)));
  InjectedFaults injected;
  if (io_.inject) io_.inject(io_.inject_ctx, state_, ti.k, run_k_, rec_.row, injected);
  run_tick_ = true;
  status_ |= rec_.row.limited ? st::kLimited : 0;
  row_ok_ = CheckRow(rec_.row, injected, ti.k);
  if (row_ok_) {
    RecordMotionRow(last_row);
    ++run_k_;
  }
  if (state_ == HostState::kRunning && run_k_ >= p_.run_ticks) OnPark();
  if (!platform_on_)
    for (int k = 0; k < 6; ++k) rec_.row.pose[k] = rec_.row.legs[k] = 0.0;
}

// The chain's input of row i, as `cue` forms it: specific force minus level
// 1 g, the rates, their central difference (one-sided at the first and the
// last row, s^-2), and the attitude from the Euler kinematics (trapezoid
// with a predictor, from 0).
// Runs in the tick: no allocation, no locks, no blocking.
washout::AircraftMotion HostMachine::ChainInput(const double u[6], int64_t i, bool last_row) noexcept {
  const double dt = dt_;
  washout::AircraftMotion a;
  a.fx = m_.cur[0];
  a.fy = m_.cur[1];
  a.fz = m_.cur[2] + kGravity;  // total -> minus level 1 g, as cue
  a.p = m_.cur[3], a.q = m_.cur[4], a.r = m_.cur[5];
  double* wd[3] = {&a.p_dot, &a.q_dot, &a.r_dot};
  for (int c = 0; c < 3; ++c) {
    const int j = c + 3;
    *wd[c] = i == 0     ? (u[j] - m_.cur[j]) / dt
             : last_row ? (m_.cur[j] - m_.prev[j]) / dt
                        : (u[j] - m_.prev[j]) / (2.0 * dt);
  }
  if (i > 0) {
    double ra[3], rb[3];
    EulerRates(m_.prev, m_.att[0], m_.att[1], ra);
    EulerRates(m_.cur, m_.att[0] + dt * ra[0], m_.att[1] + dt * ra[1], rb);
    for (int c = 0; c < 3; ++c) m_.att[c] = m_.att[c] + 0.5 * dt * (ra[c] + rb[c]);
  }
  a.phi = m_.att[0], a.theta = m_.att[1], a.psi = m_.att[2];
  return a;
}

// A good --motion run row: its motion and the simulator pilot's cue into the
// record (the log), the row into the result (reserved: never grows).
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::RecordMotionRow(bool last_row) noexcept {
  rec_.has_motion = true;
  rec_.motion_k = run_k_;
  rec_.motion_t = static_cast<double>(run_k_) * dt_;
  for (int k = 0; k < 6; ++k) rec_.motion[k] = m_.cur[k];
  // Pose run_k gives the cue of run tick run_k - 1; the first and (when the
  // run completes) the last tick repeat their neighbour's, as
  // cueing::CueTrajectory does.
  cueing::SimCue sc;
  washout::Pose pose;
  for (int k = 0; k < 6; ++k) pose[k] = rec_.row.pose[k];
  if (sim_cue_->Step(pose, &sc)) {
    rec_.sim_from = run_k_ == 2 ? 0 : run_k_ - 1;
    rec_.sim_to = last_row ? run_k_ : run_k_ - 1;
    rec_.sim_dt = dt_;
    for (int k = 0; k < 6; ++k) rec_.sim[k] = sc[k];
  }
  if (res_.motion_rows.capacity() > res_.motion_rows.size()) {
    MotionRow mr;
    mr.t = rec_.motion_t;
    for (int k = 0; k < 6; ++k) {
      mr.m[k] = m_.cur[k];
      mr.pose[k] = rec_.row.pose[k];
      mr.legs[k] = rec_.row.legs[k];
    }
    mr.limited = rec_.row.limited;
    mr.stale = m_.cur_stale;
    res_.motion_rows.push_back(mr);
  }
}

// parking and fault: the park ramp (a failing ramp latches), then settled
// held until every base is parked; then parked or faulted, the last tick.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::TickParking(const rt::TickInfo& ti) noexcept {
  const bool fault = state_ == HostState::kFault;
  if (platform_on_ && motion_.phase() == platform::Phase::kParking) {
    TakeMotion(motion_.Step(washout::AircraftMotion{}));
    status_ |= fault ? st::kFault : st::kParking;
    RampFaults(ti.k);
    ramp_stall_ = rec_.row.limited ? ramp_stall_ + 1 : 0;
    if (!SetpointOk(rec_.row) || ramp_stall_ >= kRampStallTicks) OnRampFailed(ti.k);
  }
  const bool settled = !platform_on_ || motion_.phase() == platform::Phase::kParked;
  if (state_ != HostState::kFaulted && platform_on_ && motion_.phase() == platform::Phase::kParked && !base_done_) {
    HoldLast();  // settled; the bases still parking (bounded: platform_outputs.h)
    status_ |= state_ == HostState::kFault ? st::kFault : st::kParking;
  } else if (state_ != HostState::kFaulted && settled) {
    OnSettled();
    status_ |= st::kParked;
    last_tick_ = true;
  }
}

// Every state: the fault bits, the final check of a ramp setpoint, the
// platform outputs, and the hand-off to the writer.
// Runs in the tick: no allocation, no locks, no blocking (the fast clock's
// full-queue wait excepted, EndTick).
bool HostMachine::EndTick(const rt::TickInfo& ti) noexcept {
  if (state_ == HostState::kFault) status_ |= st::kFault;
  if (state_ == HostState::kFaulted) {
    // Parked only when it is: a failed safe path holds the setpoint where it is.
    status_ |=
        st::kFault | st::kFaulted | (!platform_on_ || motion_.phase() == platform::Phase::kParked ? st::kParked : 0);
    last_tick_ = base_done_;  // the bases' park (bounded) outlasts a held setpoint too
  }
  if (platform_on_ && !run_tick_) CheckRampSetpoint(ti);  // (run ticks were checked above)
  if (platform_on_ && !row_ok_) HoldLast();               // never publish a setpoint that fails the check
  if (io_.platform)
    if (const FaultCode f = PlatformTick(*io_.platform, rec_, ti, state_); f != FaultCode::kNone) OnFault(f, ti.k);
  rec_.status = status_;
  rec_.fault = static_cast<int32_t>(fault_);
  rec_.pushed_ns = rt::MonotonicNs();
  if (!writer_.ticks().Push(rec_)) {
    // Real time: a full queue is a fault (the records are lost). With the
    // fast clock there is no deadline, and its ticks outrun any writer
    // (9000 ticks in well under a second): the tick waits for the writer,
    // up to fast_clock_writer_wait_s, rather than drop. The only place a
    // tick may wait, and only with the fast clock (tests and dry runs).
    if (fast_wait_ns_ > 0) ++writer_waits_;
    if (!writer_.PushWaiting(rec_, fast_wait_ns_)) ++dropped_;
  }
  writer_.Notify();
  return !last_tick_;
}

// A ramp tick's setpoint (engage, park, held) passes the final check or is
// not published: a failing one during engage or park is a safe park from the
// last good one.
// Runs in the tick: no allocation, no locks, no blocking.
void HostMachine::CheckRampSetpoint(const rt::TickInfo& ti) noexcept {
  if (row_ok_ && SetpointOk(rec_.row)) {
    KeepAsLast(rec_.row);
    return;
  }
  row_ok_ = false;
  if (state_ == HostState::kEngaging || state_ == HostState::kParking) {
    OnFault(FaultCode::kSetpointRange, ti.k);  // safe park from the last good one
    if (state_ == HostState::kFault) status_ |= st::kFault;
  }
}

void HostMachine::Result(HostResult& res) const {
  res.run_ticks = run_k_;
  res.completed = run_k_ >= p_.run_ticks && fault_ == FaultCode::kNone;
  res.interrupted = interrupted_;
  res.stop_value = stop_value_;
  res.fault = fault_;
  res.fault_tick = fault_tick_;
  res.final_state = state_;
  res.rms_e = run_k_ > 0 ? std::sqrt(sum_e2_ / static_cast<double>(run_k_)) : 0.0;
  res.dropped = dropped_;
  res.writer_waits = writer_waits_;
  res.limited_ticks = limited_ticks_;
  res.washout_fallbacks = washout_fallbacks_;
}

}  // namespace cybercue::host::detail
