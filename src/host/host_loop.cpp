// The real-time host loop (host_loop.h): RunHost wires the parts and runs
// the tick. The parts, each in its own file:
//   host_writer.cpp     the writer thread (publish, log, latencies)
//   host_receivers.cpp  the stick and the live-motion receiver threads
//   host_machine.cpp    the state machine: one function per transition, the tick
//   host_report.cpp     the timing report (JSON members, latency histograms)
#include "cybercue/host/host_loop.h"

#include <cmath>
#include <memory>

#include "cybercue/cueing/simulator_cue.h"
#include "cybercue/error.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/rt/latest_sample.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/transport/lcm_bus.h"
#include "host_machine.h"
#include "host_receivers.h"
#include "host_report.h"
#include "host_writer.h"

namespace cybercue::host {
namespace {

using detail::HostMachine;
using detail::MotionReceiver;
using detail::StickReceiver;
using detail::Writer;

// The tick's fixed-step loops: real time on absolute deadlines, or (tests,
// dry runs) as fast as the work allows. Both feed one TimingStats.
template <typename Tick>
rt::TimingSummary RunTicks(bool fast, double rate, Tick&& tick) {
  if (!fast) {
    rt::RtLoop loop(rate);
    loop.Run(tick);
    return loop.stats().Summary();
  }
  rt::TimingStats stats;
  int64_t prev_step = 0;
  for (int64_t k = 0;; ++k) {
    const int64_t wake = rt::MonotonicNs();
    const bool go_on = tick(rt::TickInfo{k, wake, wake, false, prev_step});
    prev_step = rt::MonotonicNs() - wake;
    stats.Record(0, prev_step, false, 0);
    if (!go_on) break;
  }
  return stats.Summary();
}

// RunHost's inputs, checked before anything starts (InputError, one line).
void CheckInputs(const HostParams& p, const HostIo& io) {
  p.Validate();
  const bool live_motion = io.motion != nullptr;
  if (live_motion) {
    p.motion.Validate();
    if (!io.motion_chain) throw InputError("host: live motion needs a washout chain");
  }
  if (!io.source && !io.live_stick && !live_motion) throw InputError("host: no stick (a source or the live stick)");
  if (io.live_stick && !io.stick_input && !io.bus)
    throw InputError("host: a live stick needs an LCM bus or a stick input");
  // A platform may listen on any network bus: a faster-than-real-time clock
  // is allowed only where no setpoint can reach one.
  if (p.fast_clock && p.platform_on && (io.dds || (io.bus && !io.bus->is_private())))
    throw InputError(
        "host: a faster-than-real-time clock is for tests and dry runs only, never with a "
        "platform attached (use --no-platform)");
  if (io.platform && (p.fast_clock || !p.platform_on))
    throw InputError("--platform-out: needs a platform and the real-time clock (not --no-platform)");
}

// The loop's scheduling (p.rt). The writer and the receiver sit on the
// stick->setpoint path: they run SCHED_FIFO just below the loop, so a CPU hog
// cannot delay a publish. rx: the receiver's handle, 0 for none.
void Schedule(const HostParams& p, Writer& writer, unsigned long rx, HostResult& res) {
  if (p.rt) {
    res.warnings = rt::ApplyRtSettings(*p.rt);
    if (rt::IsFifo() && p.rt->fifo_priority > 1) {
      for (unsigned long h : {writer.native_handle(), rx})
        if (h != 0)
          if (const auto w = rt::SetThreadFifo(h, p.rt->fifo_priority - 1); !w.empty()) res.warnings.push_back(w);
    }
  }
  res.fifo = rt::IsFifo();
}

}  // namespace

const char* StateName(HostState s) {
  switch (s) {
    case HostState::kParked:
      return "parked";
    case HostState::kEngaging:
      return "engaging";
    case HostState::kRunning:
      return "running";
    case HostState::kParking:
      return "parking";
    case HostState::kFault:
      return "fault";
    case HostState::kFaulted:
      return "faulted";
  }
  return "?";
}

const char* FaultName(FaultCode f) {
  switch (f) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kTaskNonFinite:
      return "task_non_finite";
    case FaultCode::kIntegrator:
      return "integrator_failed";
    case FaultCode::kKinematics:
      return "kinematics_failed";
    case FaultCode::kLimiterGate:
      return "limiter_gate";
    case FaultCode::kSetpointRange:
      return "setpoint_out_of_range";
    case FaultCode::kStickLost:
      return "stick_lost";
    case FaultCode::kSecondStick:
      return "second_stick";
    case FaultCode::kOverruns:
      return "overruns";
    case FaultCode::kWriterQueue:
      return "writer_queue_full";
    case FaultCode::kPublish:
      return "publish_errors";
    case FaultCode::kParkRamp:
      return "park_ramp_failed";
    case FaultCode::kMotionLost:
      return "motion_lost";
    case FaultCode::kPlatformFault:
      return "platform_fault";
    case FaultCode::kPlatformFeedbackLost:
      return "platform_feedback_lost";
    case FaultCode::kPlatformEngageTimeout:
      return "platform_engage_timeout";
    case FaultCode::kWashoutPlanner:
      return "washout_planner";
  }
  return "?";
}

void HostParams::Validate() const {
  if (run_ticks < 1) throw InputError("host: run length " + std::to_string(run_ticks) + " ticks: must be >= 1");
  if (!(stick_guard.stale_timeout > 0.0)) throw InputError("--stick-timeout-ms: must be > 0");
  if (!(stick_guard.fade_time >= 0.0)) throw InputError("--stick-fade-s: must be >= 0");
  if (!(fast_clock_writer_wait_s >= 0.0 && fast_clock_writer_wait_s <= 3600.0))
    throw InputError("fast_clock_writer_wait_s: must be in [0, 3600] s");
  if (!(stick_loss_s >= 0.0 && std::isfinite(stick_loss_s)))
    throw InputError("--stick-loss-s: must be >= 0 and finite");
  if (!(second_stick_s >= 0.0 && std::isfinite(second_stick_s)))
    throw InputError("--second-stick-s: must be >= 0 and finite");
  if (overrun_fault_count < 1) throw InputError("--overrun-fault-count: must be >= 1");
  if (!(publish_error_s > 0.0 && std::isfinite(publish_error_s)))
    throw InputError("--publish-error-s: must be > 0 and finite");
}

void MotionParams::Validate() const {
  if (!(stale_timeout > 0.0 && std::isfinite(stale_timeout))) throw InputError("--motion-timeout-ms: must be > 0");
  if (!(fade_time >= 0.0 && std::isfinite(fade_time))) throw InputError("--motion-fade-s: must be >= 0");
  if (!(loss_s >= 0.0 && std::isfinite(loss_s))) throw InputError("--motion-loss-s: must be >= 0 and finite");
  if (!(wait_s > 0.0 && std::isfinite(wait_s))) throw InputError("--motion-wait-s: must be > 0 and finite");
}

HostResult RunHost(const RunSetup& setup, const HostParams& p, const HostIo& io) {
  CheckInputs(p, io);
  const bool live_motion = io.motion != nullptr;
  transport::StickInput* stick_in = io.stick_input ? io.stick_input : io.bus;
  const double dt = setup.cfg.task.dt;
  const double rate = 1.0 / dt;

  task::RollTrackingTask task(setup.cfg.task, setup.condition, setup.motion);
  // --motion: the chain of the live motion, built as `cue` builds it (linear
  // hold) so `cue` on the run's motion reproduces its setpoints; and the
  // simulator pilot's cue from the setpoints, as the run CSV (and `cue
  // --no-actuator`) computes it: CueTrajectory's central differences at the
  // chain's cabin point, one tick late.
  std::unique_ptr<platform::MotionSystem> live_system;
  std::unique_ptr<cueing::SimulatorCue> sim_cue;
  if (live_motion) {
    washout::ChainSpec chain = *io.motion_chain;
    chain.hold = washout::Hold::kLinear;
    live_system = std::make_unique<platform::MotionSystem>(chain, setup.motion.platform, dt);
    sim_cue = std::make_unique<cueing::SimulatorCue>(io.motion_chain->cabin_point, dt);
  }
  platform::MotionSystem& motion = live_system ? *live_system : task.motion();

  rt::LatestSample slot;
  rt::LiveStick live_stick(slot, p.stick_guard);
  // (--motion has no stick: the live stick stands in, never read.)
  task::StickSource& stick = io.live_stick || live_motion ? static_cast<task::StickSource&>(live_stick) : *io.source;

  HostResult res;
  if (p.keep_rows && !live_motion) res.rows.reserve(static_cast<size_t>(p.run_ticks));  // the tick never grows it
  if (p.keep_rows && live_motion) res.motion_rows.reserve(static_cast<size_t>(p.run_ticks));

  Writer writer(io, rate);
  writer.Start();
  StickReceiver stick_rx(slot, writer);
  if (io.live_stick) stick_rx.Start(*stick_in);
  MotionReceiver motion_rx;
  if (live_motion) motion_rx.Start(*io.motion);
  Schedule(p, writer,
           stick_rx.running()    ? stick_rx.native_handle()
           : motion_rx.running() ? motion_rx.native_handle()
                                 : 0UL,
           res);

  HostMachine machine({p, io, task, motion, sim_cue.get(), stick, live_stick, stick_rx.lock(),
                       live_motion ? &motion_rx : nullptr, writer, res, dt});
  machine.Configure();
  res.timing = RunTicks(p.fast_clock, rate, [&](const rt::TickInfo& ti) noexcept { return machine.Tick(ti); });

  // ---- Shutdown: stop the receiver, drain and flush the writer. ----
  stick_rx.Stop();
  motion_rx.Stop();
  writer.Stop();

  machine.Result(res);
  res.publish_errors = writer.publish_errors();
  res.dds_errors = writer.dds_errors();
  const detail::StickLock& lock = stick_rx.lock();
  res.stick.received = lock.received;
  res.stick.nonfinite = lock.nonfinite;
  res.stick.undecodable = lock.undecodable;
  res.stick.invalid = lock.invalid;
  res.stick.foreign = lock.foreign.load();
  res.stick.guard = live_stick.guard().counts();
  res.motion = motion_rx.counts();
  if (live_motion && !machine.motion_started() && res.motion.bad_version > 0)
    res.motion_error = "--motion " + io.motion->name() + ": packet version " +
                       std::to_string(res.motion.last_bad_version) + " is not FGNetFDM version 24 or 25 (" +
                       std::to_string(res.motion.bad_version) + " such packets, none valid)";
  detail::TimingReport(writer, io.live_stick, rate, res);
  return res;
}

}  // namespace cybercue::host
