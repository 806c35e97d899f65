#pragma once
// The real-time host loop, as a library: `cybercue host` parses flags and
// wires transports; `cybercue session` runs it once per run; tests run it
// in-process with a fast clock and memq:// LCM, no process and no network.
//
// One state machine (HostState) is the only record of where the platform is.
// Its states, and what each tick does in them:
//
//   parked ──► engaging ──► running ──► parking ──► parked        (normal path)
//      │           │           │           │
//      │           └───────────┴───────────┴──fault──► fault ──► faulted
//      │                                               (safe park) (latched)
//   parked:   nothing moves; the first tick plans the engage ramp.
//   engaging: the platform ramps from settled to neutral (minimum-jerk, within
//             leg speed), the task is held at rest.
//   running:  one task tick per loop tick: stick -> task -> washout ->
//             limiter -> IK -> setpoints; state and setpoints published.
//   parking:  the normal park ramp from the current setpoint to settled (end
//             of run, signal, operator abort).
//   fault:    a detected fault (FaultCode) started a safe park from the LAST
//             GOOD setpoint along the platform's park ramp; the run is over.
//             If the ramp cannot be planned the setpoint is held.
//   faulted:  settled (or held), latched until the process restarts: the loop
//             ends and RunHost returns the fault.
// A fault during a park (normal or safe) keeps parking; the first fault code
// is the one reported.
//
// With platform outputs (HostIo::platform, platform_outputs.h) the bases'
// own state gates two transitions: engaging -> running waits (at neutral)
// until every base reports ENGAGED, and parking/fault -> parked/faulted waits
// (settled) until every base is parked (bounded); a base's fault is a host
// fault (platform_fault, platform_feedback_lost, platform_engage_timeout).
//
// Every published setpoint passes a final check (legs within [leg_min,
// leg_max], |Δleg| <= leg_speed_max·dt, finite); one that fails is never
// published: the previous setpoint is re-published and the safe park begins
// from it.
//
// Threads: the loop (the tick: no allocation, no locks, no blocking; the one
// exception is the fast clock, which has no deadline and waits for room in a
// full writer queue: fast_clock_writer_wait_s), a writer (encodes, publishes
// LCM/DDS, writes the LCM log; fed by an SPSC queue), and, with a live stick,
// a receiver (CYBERCUE_STICK -> seqlock); with live motion (HostIo::motion)
// a motion receiver instead (decode, check -> rt::LatestMotion seqlock);
// with platform outputs their link and sender threads (SPSC rings both ways).
//
// Live motion (--motion): in running, each tick takes the latest valid
// sample (faded to neutral while the stream is stale) and steps the chain
// with the previous tick's input, so the angular acceleration is the central
// difference of the rates, as `cue` forms it; the run starts at the first
// valid sample. The writer publishes and logs each run tick's motion
// (CYBERCUE_MOTION) and, one tick later, the simulator pilot's cue from the
// setpoints (CYBERCUE_MOTION_SIM, cueing::SimulatorCue at the cabin point).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cybercue/host/run_setup.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/stick_guard.h"
#include "cybercue/rt/timing_stats.h"
#include "cybercue/task/roll_tracking_task.h"
#include "cybercue/task/stick_source.h"
#include "cybercue/transport/motion_source.h"
#include "cybercue/washout/chain.h"

namespace cybercue::transport {
class MotionSource;
struct SetpointsMsg;
struct StateMsg;
class LcmBus;
class StickInput;
class LcmLogWriter;
class DdsPublisher;
}  // namespace cybercue::transport

namespace cybercue::host {

class PlatformOutputs;

enum class HostState : int32_t { kParked, kEngaging, kRunning, kParking, kFault, kFaulted };
const char* StateName(HostState s);

// Why the host faulted. The numeric values are the wire `fault` codes
// (setpoints and state messages, timing JSON); keep them stable.
enum class FaultCode : int32_t {
  kNone = 0,
  kTaskNonFinite = 1,  // a non-finite value in the task (aircraft, washout, pilot)
  kIntegrator = 2,     // the aircraft integrator failed a step
  kKinematics = 3,     // IK/FK failure in the motion system
  kLimiterGate = 4,    // the limiter's final gate held the setpoint
  kSetpointRange = 5,  // a setpoint out of stroke or speed about to be published
  kStickLost = 6,      // stick invalid/stale/unplugged beyond the configured time
  kSecondStick = 7,    // another stick publisher persisted
  kOverruns = 8,       // N consecutive overruns
  kWriterQueue = 9,    // the writer queue was full
  kPublish = 10,       // LCM/DDS publish errors for longer than the allowed time
  kParkRamp = 11,      // the safe park ramp could not be planned: setpoint held
  kMotionLost = 12,    // live motion stale beyond the fade + loss time, or none within the wait
  // --platform-out moog6dof2000e:// (platform_outputs.h):
  kPlatformFault = 13,          // the base reports FAULT_1/2/3 or a latched fault word (or an operator DISABLE)
  kPlatformFeedbackLost = 14,   // no feedback from the base for the configured time while commanding
  kPlatformEngageTimeout = 15,  // the base did not report ENGAGED within the engage timeout
  kWashoutPlanner = 16,         // the washout's planner stage faulted: an MPC chain's fallback persisted
};
const char* FaultName(FaultCode f);

// The exit code `cybercue host` (and `session`) use for a fault: distinct from
// bad input (1) and from a signal (128 + signal number).
inline constexpr int kFaultExitCode = 3;

enum class StickLossAction { kPark, kHoldZero };

// Live aircraft motion (host --motion): the platform flies the motion of a
// flight model through the same state machine, limiter, final check and
// faults as the roll task.
struct MotionParams {
  double stale_timeout = 0.1;  // s without a valid sample: stale, the cue fades to neutral
  double fade_time = 0.5;      // s, the fade from the last sample to neutral (linear)
  double loss_s = 2.0;         // s stale after the fade before the fault motion_lost
  double wait_s = 60.0;        // s after the engage for the first valid sample, else motion_lost
  void Validate() const;
};

// Constant parameters, checked once by Validate() (InputError naming the
// field).
struct HostParams {
  int64_t run_ticks = 0;                   // ticks of tracking run, >= 1
  bool platform_on = true;                 // false: no ramps, setpoints published as zero + no-platform bit
  bool fast_clock = false;                 // no sleeping between ticks: tests and dry runs only; with
                                           // platform_on only when no setpoint can reach a platform
                                           // (no DDS, LCM bus absent or memq:// / file://). A full
                                           // writer queue then makes the tick wait for the writer (up to
                                           // fast_clock_writer_wait_s) instead of faulting writer_queue_full
  double fast_clock_writer_wait_s = 10.0;  // fast clock: s a tick waits for room in the writer's
                                           // queue before the record is dropped (a fault); 0: at once
  rt::StickGuardParams stick_guard;        // live stick: stale timeout and fade
  StickLossAction stick_loss = StickLossAction::kPark;
  double stick_loss_s = 2.0;     // s stale/invalid after the fade before stick_loss acts
  double second_stick_s = 0.5;   // s a foreign stick stream may persist before it faults
  int overrun_fault_count = 10;  // consecutive overruns that fault (>= 1)
  double publish_error_s = 0.1;  // s of continuous publish errors that fault
  bool keep_rows = true;         // keep every run row in the result (run CSV)
  MotionParams motion;           // with HostIo::motion
  // Scheduling of the loop thread (SCHED_FIFO, mlock, CPU) and, one priority
  // below, of the writer and receiver; null: leave the scheduling alone.
  const rt::RtSettings* rt = nullptr;
  void Validate() const;
};

// One run tick of a --motion run: the motion as the chain used it and the
// setpoint flown.
struct MotionRow {
  double t = 0.0;                       // s, run tick * dt (0 at the first valid sample)
  double m[6] = {0, 0, 0, 0, 0, 0};     // fx fy fz (m/s^2, total) p q r (rad/s), faded when stale
  double pose[6] = {0, 0, 0, 0, 0, 0};  // m, rad
  double legs[6] = {0, 0, 0, 0, 0, 0};  // m
  bool limited = false;
  bool stale = false;
};

struct InjectedFaults {
  bool gate_hold = false;   // as if the limiter's final gate had held this tick
  bool kinematics = false;  // as if IK/FK had failed this tick
};

// The edges. Everything may be null except a stick: `source` (a file, the
// simulated pilot, a test's fake) or `live_stick` (CYBERCUE_STICK on `bus`).
struct HostIo {
  transport::LcmBus* bus = nullptr;
  transport::LcmLogWriter* log = nullptr;
  transport::DdsPublisher* dds = nullptr;
  task::StickSource* source = nullptr;
  bool live_stick = false;
  // The live stick's source; null: CYBERCUE_STICK on `bus`.
  transport::StickInput* stick_input = nullptr;
  // Nonzero: park now (a signal number, or any value for an operator abort).
  // Read once per tick.
  const std::atomic<int>* stop = nullptr;
  // Fake transports (tests): called on the writer thread for every message
  // published, after LCM; returning false counts as a publish error.
  std::function<bool(const transport::SetpointsMsg&)> setpoints_sink;
  std::function<bool(const transport::StateMsg&)> state_sink;
  // Test hook (fault injection): called in every tick after the row was
  // produced (the task's row in running, the ramp's setpoint otherwise) and
  // before any check, to corrupt the row or to report a limiter gate hold or
  // a kinematics failure as if the motion system had. run_k is the run tick
  // (-1 outside running). Must follow the tick's rules.
  void (*inject)(void* ctx, HostState state, int64_t host_tick, int64_t run_k, task::RunRow& row,
                 InjectedFaults& f) noexcept = nullptr;
  void* inject_ctx = nullptr;
  // Live aircraft motion instead of the roll task (no stick then): read by a
  // receiver thread; the chain is `motion_chain` (its hold is set to linear,
  // as cue's default) on the setup's platform at the task's dt.
  transport::MotionSource* motion = nullptr;
  const washout::ChainSpec* motion_chain = nullptr;
  // Platform outputs (host --platform-out): stepped once per tick with the
  // published setpoint; the run starts only when every base reports ENGAGED,
  // the loop ends only when every base is parked (platform_outputs.h); their
  // faults are host faults; each feedback packet is logged
  // (CYBERCUE_PLATFORM_FEEDBACK). Started and stopped by the caller.
  PlatformOutputs* platform = nullptr;
};

struct StickCounts {
  int64_t received = 0, nonfinite = 0, undecodable = 0, invalid = 0;
  int64_t foreign = 0;  // samples of another publisher or a second seq stream, rejected
  rt::StickGuardCounts guard;
};

struct HostResult {
  int64_t run_ticks = 0;     // run ticks stepped
  bool completed = false;    // every run tick ran
  bool interrupted = false;  // *stop ended the run
  int stop_value = 0;        // the value *stop had
  FaultCode fault = FaultCode::kNone;
  int64_t fault_tick = -1;  // host tick at which the fault was detected
  HostState final_state = HostState::kParked;
  std::vector<task::RunRow> rows;  // run rows (keep_rows), tick 0 .. run_ticks-1
  double rms_e = 0.0;              // rad, RMS of e over the run rows stepped
  rt::TimingSummary timing;
  std::string timing_extra;  // further JSON members for rt::TimingJson
  StickCounts stick;
  int64_t dropped = 0, publish_errors = 0, dds_errors = 0;
  int64_t writer_waits = 0;       // fast clock: ticks that waited for room in the writer's queue
  int64_t limited_ticks = 0;      // run ticks whose setpoint the limiter changed (timing JSON limited_ticks)
  int64_t washout_fallbacks = 0;  // run ticks an MPC chain fell back to its shifted plan (washout_fallbacks)
  bool fifo = false;
  std::vector<std::string> warnings;  // scheduling settings refused (one line each)
  // Live stick latencies (see docs/realtime.md): arrival at the host ->
  // setpoints published, split into the wait for the tick and the processing;
  // and sender stamp -> published.
  rt::Histogram arrival_to_publish, arrival_wait, arrival_processing, sender_to_publish;
  int64_t arrival_over_bound = 0;
  int64_t period_ns = 0;
  // --motion runs.
  std::vector<MotionRow> motion_rows;  // (keep_rows) run tick 0 .. run_ticks-1
  transport::MotionCounts motion;
  std::string motion_error;  // one line when the source sent only packets it cannot decode
};

// Runs one host session: engage, the run, park (or a safe park on a fault).
// Throws InputError for bad parameters before anything moves; never throws
// once the loop started.
HostResult RunHost(const RunSetup& setup, const HostParams& p, const HostIo& io);

}  // namespace cybercue::host
