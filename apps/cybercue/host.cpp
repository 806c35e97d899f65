// cybercue host: the tracking loop in real time. This file only parses flags,
// opens the transports (LCM, the LCM log, Fast DDS) and reports; the loop, its
// state machine, faults and threads are the library's host::RunHost
// (include/cybercue/host/host_loop.h).
// Exit codes: 0 done, 1 bad input, 3 a fault (safe park, latched), 128 + N
// stopped by signal N (parked).
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "command.h"
#include "run_inputs.h"
#include "cybercue/error.h"
#include "cybercue/config/task_config.h"
#include "cybercue/drivers/platform_url.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/host/platform_outputs.h"
#include "cybercue/io/csv.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/stick_guard.h"
#include "cybercue/rt/timing_stats.h"
#include "cybercue/task/recorded_stick.h"
#include "cybercue/transport/dds_publisher.h"
#include "cybercue/transport/dds_stick.h"
#include "cybercue/transport/lcm_bus.h"
#include "rt_flags.h"
#include "washout_arg.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/transport/motion_source.h"

namespace cybercue::app {
namespace {

constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct HostOptions {
  RunInputs run;  // --config, --condition, --platform, --washout
  std::string stick;
  double duration = -1.0;  // s; < 0: the task file's duration
  double rate = 0.0;       // Hz; 0: the task file's sample rate
  std::string lcm_url = kDefaultLcmUrl;
  bool dds = false;
  int dds_domain = 0;
  bool dds_loopback = false;
  std::string dds_security;           // --stick dds: folder of scripts/make-dds-security.sh
  std::string dds_identity = "host";  // its <name>_cert.pem, <name>_key.pem, permissions_<name>.p7s
  int dds_wait_readers = 0;           // wait (up to 10 s) for this many matched readers per topic
  std::string log;
  std::string csv;
  std::string timing_out;
  double stick_timeout_ms = 100.0;
  double stick_fade_s = 0.5;
  std::string stick_loss = "park";  // park | hold_zero
  double stick_loss_s = 2.0;
  double second_stick_s = 0.5;
  int overrun_fault_count = 10;
  PilotInputs pilot;  // with --stick pilot
  bool no_platform = false;
  rt::RtSettings rt;
  // --motion SOURCE: fly a live flight model's motion instead of the roll task.
  std::string motion;
  double motion_timeout_ms = 100.0;
  double motion_fade_s = 0.5;
  double motion_loss_s = 2.0;
  double motion_wait_s = 60.0;
  // --platform-out URL (repeatable): motion bases and rigs beside LCM/DDS.
  std::vector<std::string> platform_out;
  host::PlatformOutputParams platform_params;
};

std::atomic<int> g_signal{0};
extern "C" void HostOnStopSignal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }
// The operator's platform commands: SIGUSR1 asks for a RESET (sent only while
// a base reports FAULT_2), SIGUSR2 is the emergency DISABLE.
std::atomic<host::PlatformOutputs*> g_outputs{nullptr};
extern "C" void HostOnPlatformSignal(int sig) {
  host::PlatformOutputs* o = g_outputs.load(std::memory_order_relaxed);
  if (!o) return;
  if (sig == SIGUSR1)
    o->RequestReset();
  else
    o->RequestEmergencyDisable();
}

// Fails early (before the run) if `path` cannot be written, without leaving
// anything behind.
void CheckWritable(const std::string& path) {
  io::AtomicFile probe(path);  // throws naming the file; removes its temporary
}

// The --motion run's CSV: cue's cue.csv columns (cueing::CueTableOf): the
// motion as the chain used it (total), the setpoints flown, and the simulator
// pilot's cue from the setpoints with the perceived motion of both; then
// `extra` (the bases' columns with --platform-out), if any.
void WriteMotionCsv(const std::string& path, const std::vector<host::MotionRow>& rows, const washout::ChainSpec& chain,
                    double dt, const io::ExtraColumns* extra = nullptr) {
  const size_t n = rows.size();
  std::vector<double> t(n), limited(n);
  std::array<std::vector<double>, 6> u, legs;
  for (auto& v : u) v.resize(n);
  for (auto& v : legs) v.resize(n);
  std::vector<washout::Pose> poses(n);
  for (size_t k = 0; k < n; ++k) {
    t[k] = rows[k].t;
    limited[k] = rows[k].limited ? 1.0 : 0.0;
    for (size_t i = 0; i < 6; ++i) {
      u[i][k] = rows[k].m[i];
      legs[i][k] = rows[k].legs[i];
      poses[k][static_cast<int>(i)] = rows[k].pose[i];
    }
  }
  cueing::CueResult r;
  r.table = cueing::CueTableOf(t, u, kGravity, poses, poses, legs, limited, chain.aircraft_point, chain.cabin_point, dt,
                               cueing::LoadPerceptionFile(cueing::DefaultPerceptionFile()), washout::Hold::kLinear);
  if (extra)
    for (size_t c = 0; c < extra->names.size(); ++c) {
      r.table.names.push_back(extra->names[c]);
      r.table.columns.push_back(extra->values[c]);
    }
  io::AtomicFile f(path);
  const std::string text = cueing::CueCsvText(r);
  if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size())
    throw InputError("--csv " + path + ": cannot write");
  f.Commit();
}

// What a host run is, from the flags: checked and resolved before anything
// is opened.
struct HostRun {
  bool live_motion = false;
  host::RunSetup resolved;
  washout::ChainSpec motion_chain;  // --motion: the live chain
  double rate = 0.0;                // Hz
  int64_t n = 0;                    // run ticks
  host::HostParams hp;
};

// --motion excludes the roll task's flags and flies the task file's first
// condition's platform; without it --stick and --condition are required.
RunInputs CheckRunFlags(const HostOptions& o) {
  RunInputs run_in = o.run;
  if (!o.motion.empty()) {
    if (!o.stick.empty()) throw InputError("--stick: not with --motion (the live motion flies the platform)");
    if (!o.run.condition.empty())
      throw InputError("--condition: not with --motion (the live motion flies the platform)");
    if (!o.pilot.file.empty()) throw InputError("--pilot: not with --motion");
    run_in.washout.clear();  // --washout is the live chain (below), not the condition's
    const auto cfg0 = config::LoadTaskConfig(o.run.config.empty() ? config::DefaultTaskFile() : o.run.config);
    if (cfg0.conditions.empty()) throw InputError("--config: no motion conditions");
    run_in.condition = cfg0.conditions.front().name;
  } else {
    if (o.stick.empty()) throw InputError("--stick is required (or --motion SOURCE)");
    if (o.run.condition.empty()) throw InputError("--condition is required (or --motion SOURCE)");
  }
  // --platform-out: every URL checked before anything is loaded; a Moog base
  // flies the Moog platform file unless --platform names another.
  bool any_moog = false;
  for (const auto& u : o.platform_out)
    any_moog |= drivers::ParsePlatformUrl(u).kind == drivers::PlatformUrl::Kind::kMoog;
  if (!o.platform_out.empty() && o.no_platform) throw InputError("--platform-out: not with --no-platform");
  o.platform_params.Validate();
  if (any_moog && run_in.platform.empty())
    run_in.platform = config::DefaultConfigDir() + "/platform/moog-6dof2000e.yaml";
  return run_in;
}

host::HostParams HostParamsOf(const HostOptions& o, int64_t n) {
  host::HostParams hp;
  hp.run_ticks = n;
  hp.platform_on = !o.no_platform;
  hp.stick_guard.stale_timeout = o.stick_timeout_ms * 1e-3;
  hp.stick_guard.fade_time = o.stick_fade_s;
  hp.stick_loss = o.stick_loss == "hold_zero" ? host::StickLossAction::kHoldZero : host::StickLossAction::kPark;
  hp.stick_loss_s = o.stick_loss_s;
  hp.second_stick_s = o.second_stick_s;
  hp.overrun_fault_count = o.overrun_fault_count;
  hp.keep_rows = !o.csv.empty();
  hp.rt = &o.rt;
  hp.motion.stale_timeout = o.motion_timeout_ms * 1e-3;
  hp.motion.fade_time = o.motion_fade_s;
  hp.motion.loss_s = o.motion_loss_s;
  hp.motion.wait_s = o.motion_wait_s;
  hp.Validate();
  if (!o.motion.empty()) hp.motion.Validate();
  return hp;
}

HostRun ResolveHostRun(const HostOptions& o) {
  HostRun run;
  run.live_motion = !o.motion.empty();
  const RunInputs in = CheckRunFlags(o);
  run.resolved = host::ResolveRun(in.config, in.condition, in.platform, in.washout);
  if (run.live_motion) {
    std::string label;
    run.motion_chain = ResolveWashout(o.run.washout.empty() ? "classical" : o.run.washout, &label);
  }
  auto& cfg = run.resolved.cfg;
  if (o.rate != 0.0) {
    if (!(o.rate > 0.0 && o.rate <= 1000.0))
      throw InputError("--rate " + std::to_string(o.rate) + ": must be in (0, 1000] Hz");
    cfg.task.dt = 1.0 / o.rate;
  }
  run.rate = 1.0 / cfg.task.dt;
  if (o.duration != -1.0 && !(o.duration > 0.0 && std::isfinite(o.duration)))
    throw InputError("--duration " + std::to_string(o.duration) + ": must be > 0 s");
  run.n = o.duration > 0.0 ? std::llround(o.duration / cfg.task.dt) : cfg.task.ticks();
  if (run.n < 1) throw InputError("--duration " + std::to_string(o.duration) + ": shorter than one tick");
  run.hp = HostParamsOf(o, run.n);
  return run;
}

// The edges a run opens, declared in the order they are opened (so closed
// in reverse).
struct HostEdges {
  std::unique_ptr<pilot::SimulatedPilot> sim_pilot;  // --stick pilot
  std::unique_ptr<task::RecordedStick> file_stick;   // --stick FILE (empty otherwise)
  std::unique_ptr<host::PlatformOutputs> outputs;
  std::unique_ptr<transport::DdsStickReader> dds_stick;
  std::unique_ptr<transport::LcmBus> bus;
  std::unique_ptr<transport::LcmLogWriter> log;
  std::unique_ptr<transport::DdsPublisher> dds;
  std::unique_ptr<transport::MotionSource> motion_src;
};

// --stick pilot or a stick file (--stick lcm/dds: the live stick).
void OpenStickSource(const HostOptions& o, const HostRun& run, HostEdges& e) {
  const bool live = o.stick == "lcm" || o.stick == "dds";
  const bool use_pilot = o.stick == "pilot";
  if (use_pilot) {
    e.sim_pilot = o.pilot.Make(run.resolved);
  } else if (!o.pilot.file.empty()) {
    throw InputError("--pilot: only with --stick pilot");
  }
  const double dt = run.resolved.cfg.task.dt;
  e.file_stick = std::make_unique<task::RecordedStick>(
      !live && !use_pilot && !run.live_motion ? io::LoadStickCsv(o.stick, dt, run.n) : std::vector<double>{});
}

// --stick dds: rt/cybercue/stick over Fast DDS with DDS Security, never without.
void OpenDdsStick(const HostOptions& o, HostEdges& e) {
  if (o.stick == "dds") {
    if (o.dds_security.empty())
      throw InputError(
          "--stick dds: needs --dds-security DIR (made by scripts/make-dds-security.sh, docs/dds-security.md)");
    transport::DdsStickOptions so;
    so.domain = o.dds_domain;
    so.loopback_only = o.dds_loopback;
    so.security = transport::DdsSecurity::FromDir(o.dds_security, o.dds_identity);
    e.dds_stick = std::make_unique<transport::DdsStickReader>(so);
  } else if (!o.dds_security.empty() && !o.dds) {
    throw InputError("--dds-security: only with --stick dds or --dds");
  }
}

// --dds: with --dds-security the state and setpoints go out under the
// host's identity too (only the host may write them: the lab's permissions).
void OpenDdsPublisher(const HostOptions& o, HostEdges& e) {
  if (!o.dds) return;
  transport::DdsOptions dopt{o.dds_domain, o.dds_loopback, {}, nullptr};
  if (!o.dds_security.empty()) {
    const auto sec = transport::DdsSecurity::FromDir(o.dds_security, o.dds_identity);
    transport::CheckSecurityFiles(sec);
    dopt.properties = transport::SecurityProperties(sec);
  } else {
    std::fprintf(stderr, "cybercue host: note: --dds without --dds-security: state and setpoints unauthenticated\n");
  }
  e.dds = std::make_unique<transport::DdsPublisher>(dopt);
}

// --dds-wait-readers: the topics are volatile, a reader sees only what is
// written after it matched. Waiting here (before the loop) lets a peer see
// the whole run.
void WaitForDdsReaders(const HostOptions& o, transport::DdsPublisher* dds) {
  if (o.dds_wait_readers < 0) throw InputError("--dds-wait-readers: must be >= 0");
  if (o.dds_wait_readers > 0 && !dds) throw InputError("--dds-wait-readers: only with --dds");
  if (!dds || o.dds_wait_readers == 0) return;
  const int64_t until = rt::MonotonicNs() + 10'000'000'000LL;
  while ((dds->matched_state() < o.dds_wait_readers || dds->matched_setpoints() < o.dds_wait_readers) &&
         rt::MonotonicNs() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (dds->matched_state() < o.dds_wait_readers || dds->matched_setpoints() < o.dds_wait_readers)
    std::fprintf(stderr,
                 "cybercue host: warning: --dds-wait-readers %d: after 10 s only %d state and %d "
                 "setpoints readers matched; starting anyway\n",
                 o.dds_wait_readers, dds->matched_state(), dds->matched_setpoints());
  // Matching is seen from the writer's side first; give the readers a moment
  // to match the writers too, or their first samples would be dropped.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}

// Everything the run needs opened, in this order: the stick source, the
// output files' check, the platform outputs (their ports and devices, before
// any file is written), the DDS stick, LCM, the log, DDS, the wait for DDS
// readers, and the --motion source (bound before anything moves, so the
// flight model can start sending as soon as the host runs).
void OpenEdges(const HostOptions& o, const HostRun& run, HostEdges& e) {
  OpenStickSource(o, run, e);
  for (const auto* p : {&o.csv, &o.timing_out})
    if (!p->empty()) CheckWritable(*p);
  if (!o.platform_out.empty()) {
    e.outputs = std::make_unique<host::PlatformOutputs>(o.platform_out, run.resolved.motion.platform,
                                                        run.resolved.cfg.task.dt, o.platform_params);
    if (run.hp.keep_rows) e.outputs->ReserveRows(static_cast<size_t>(run.n));
  }
  OpenDdsStick(o, e);
  e.bus = std::make_unique<transport::LcmBus>(o.lcm_url);
  if (!o.log.empty()) e.log = std::make_unique<transport::LcmLogWriter>(o.log);
  OpenDdsPublisher(o, e);
  WaitForDdsReaders(o, e.dds.get());
  if (run.live_motion)
    e.motion_src = transport::OpenMotionSource(o.motion, e.bus.get(), {o.dds_domain, o.dds_loopback});
}

host::HostIo HostIoOf(const HostOptions& o, const HostRun& run, HostEdges& e) {
  const bool live = o.stick == "lcm" || o.stick == "dds";
  host::HostIo io;
  io.motion = e.motion_src.get();
  io.motion_chain = run.live_motion ? &run.motion_chain : nullptr;
  io.bus = e.bus.get();
  io.log = e.log.get();
  io.dds = e.dds.get();
  io.live_stick = live;
  io.stick_input = e.dds_stick.get();  // null: CYBERCUE_STICK on the LCM bus
  io.source = live || run.live_motion ? nullptr
              : o.stick == "pilot"    ? static_cast<task::StickSource*>(e.sim_pilot.get())
                                      : e.file_stick.get();
  io.stop = &g_signal;
  io.platform = e.outputs.get();
  return io;
}

// SIGINT/SIGTERM park; with platform outputs SIGUSR1/SIGUSR2 are the
// operator's RESET and DISABLE, and the outputs start (their 60 Hz stream
// SCHED_FIFO one below the loop, beside the writer, when the loop is).
void InstallSignals(const HostOptions& o, host::PlatformOutputs* outputs) {
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = HostOnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  if (!outputs) return;
  g_outputs.store(outputs);
  struct sigaction su {};
  su.sa_handler = HostOnPlatformSignal;
  sigemptyset(&su.sa_mask);
  sigaction(SIGUSR1, &su, nullptr);
  sigaction(SIGUSR2, &su, nullptr);
  outputs->Start();
  if (o.rt.fifo_priority > 1)
    for (const auto& w : outputs->SetThreadsFifo(o.rt.fifo_priority - 1))
      std::fprintf(stderr, "cybercue host: warning: %s\n", w.c_str());
}

// Every row up to the fault (or the end) is kept: a fault does not lose the
// record of what led to it. With a Moog base: base_state, base_fault and its
// pose after the columns.
void WriteRunFiles(const HostOptions& o, const HostRun& run, const host::HostResult& r,
                   const host::PlatformOutputs* outputs, const std::string& extra) {
  if (!o.csv.empty()) {
    const io::ExtraColumns base = outputs ? outputs->Columns() : io::ExtraColumns{};
    const io::ExtraColumns* cols = base.names.empty() ? nullptr : &base;
    if (run.live_motion)
      WriteMotionCsv(o.csv, r.motion_rows, run.motion_chain, run.resolved.cfg.task.dt, cols);
    else
      io::WriteRunCsv(o.csv, r.rows, cols);
  }
  if (!o.timing_out.empty()) rt::WriteTimingJson(o.timing_out, r.timing, extra);
}

// The live stick's counts and latencies (docs/realtime.md), on stderr.
void PrintStickReport(const host::HostResult& r) {
  const auto& c = r.stick.guard;
  std::fprintf(stderr,
               "cybercue host: stick: received %lld, rejected non-finite %lld (seen by %lld ticks), "
               "undecodable %lld, invalid (no device) %lld, foreign rejected %lld, stale events %lld "
               "(%lld ticks), missed reads %lld\n",
               static_cast<long long>(r.stick.received), static_cast<long long>(r.stick.nonfinite),
               static_cast<long long>(c.rejected), static_cast<long long>(r.stick.undecodable),
               static_cast<long long>(r.stick.invalid), static_cast<long long>(r.stick.foreign),
               static_cast<long long>(c.stale_events), static_cast<long long>(c.stale_ticks),
               static_cast<long long>(c.missed_reads));
  const auto& a = r.arrival_to_publish;
  const auto& wt = r.arrival_wait;
  const auto& pr = r.arrival_processing;
  std::fprintf(stderr,
               "cybercue host: stick->setpoint latency us (arrival at host to publish): p50 %.1f "
               "p99 %.1f max %.1f over %lld samples, %lld over the bound of %lld us; of which "
               "waiting for the tick p50 %.1f p99 %.1f max %.1f, processing p50 %.1f p99 %.1f max %.1f\n",
               a.PercentileUs(0.5), a.PercentileUs(0.99), a.max_us(), static_cast<long long>(a.count()),
               static_cast<long long>(r.arrival_over_bound), static_cast<long long>((r.period_ns + 1'000'000) / 1000),
               wt.PercentileUs(0.5), wt.PercentileUs(0.99), wt.max_us(), pr.PercentileUs(0.5), pr.PercentileUs(0.99),
               pr.max_us());
  const auto& h = r.sender_to_publish;
  std::fprintf(stderr,
               "cybercue host: stick->setpoint latency us (sender stamp to publish): p50 %.1f "
               "p99 %.1f max %.1f over %lld samples\n",
               h.PercentileUs(0.5), h.PercentileUs(0.99), h.max_us(), static_cast<long long>(h.count()));
}

// The run's report lines on stderr: rate and scheduling, timing, the live
// stick, the motion source, the platform outputs, the writer's losses.
void PrintReport(const HostOptions& o, const HostRun& run, const host::HostResult& r,
                 const host::PlatformOutputs* outputs) {
  std::fprintf(stderr, "cybercue host: %.0f Hz %s, %lld run ticks%s\n", run.rate, r.fifo ? "SCHED_FIFO" : "SCHED_OTHER",
               static_cast<long long>(r.run_ticks),
               r.interrupted && r.fault == host::FaultCode::kNone ? " (stopped by signal, parked)" : "");
  std::fprintf(stderr, "cybercue host: timing: %s\n", rt::TimingLine(r.timing).c_str());
  if (o.stick == "lcm" || o.stick == "dds") PrintStickReport(r);
  if (run.live_motion) {
    const auto& m = r.motion;
    std::fprintf(stderr,
                 "cybercue host: motion %s: packets %lld, accepted %lld, rejected: non-finite %lld, out of "
                 "range %lld, out of order %lld, unknown version %lld, bad size %lld, other %lld\n",
                 o.motion.c_str(), static_cast<long long>(m.packets), static_cast<long long>(m.accepted),
                 static_cast<long long>(m.nonfinite), static_cast<long long>(m.out_of_range),
                 static_cast<long long>(m.out_of_order), static_cast<long long>(m.bad_version),
                 static_cast<long long>(m.bad_size), static_cast<long long>(m.not_mine));
  }
  if (outputs)
    for (const auto& line : outputs->Report()) std::fprintf(stderr, "cybercue host: %s\n", line.c_str());
  if (r.dropped || r.publish_errors || r.dds_errors)
    std::fprintf(stderr,
                 "cybercue host: warning: %lld records dropped (writer queue full), %lld LCM "
                 "publish errors, %lld DDS write errors\n",
                 static_cast<long long>(r.dropped), static_cast<long long>(r.publish_errors),
                 static_cast<long long>(r.dds_errors));
}

// 0 done, 3 a fault (its line on stderr), 128 + N stopped by signal N.
int ExitCode(const host::HostResult& r) {
  if (r.fault != host::FaultCode::kNone) {
    std::fprintf(stderr,
                 "cybercue host: FAULT %d (%s) at host tick %lld after %lld run ticks: safe park, %s; "
                 "exit %d\n",
                 static_cast<int>(r.fault), host::FaultName(r.fault), static_cast<long long>(r.fault_tick),
                 static_cast<long long>(r.run_ticks),
                 r.final_state == host::HostState::kFaulted ? "latched" : host::StateName(r.final_state),
                 host::kFaultExitCode);
    return host::kFaultExitCode;
  }
  if (r.interrupted) return 128 + r.stop_value;
  return 0;
}

// `cybercue host`: everything validated and opened before anything starts,
// then the library's loop, then the files and the report.
int RunHostCommand(const HostOptions& o) {
  const HostRun run = ResolveHostRun(o);
  HostEdges e;
  OpenEdges(o, run, e);
  const host::HostIo io = HostIoOf(o, run, e);
  InstallSignals(o, e.outputs.get());

  const host::HostResult r = host::RunHost(run.resolved, run.hp, io);
  if (e.outputs) e.outputs->Stop();
  e.dds.reset();
  e.dds_stick.reset();
  e.log.reset();
  for (const auto& w : r.warnings) std::fprintf(stderr, "cybercue host: warning: %s\n", w.c_str());

  if (!r.motion_error.empty()) {
    std::fprintf(stderr, "cybercue host: %s\n", r.motion_error.c_str());
    return 1;
  }
  // With platform outputs the timing JSON ends with their state and counts.
  const std::string extra = e.outputs ? r.timing_extra + ", " + e.outputs->JsonMember() : r.timing_extra;
  WriteRunFiles(o, run, r, e.outputs.get(), extra);
  PrintReport(o, run, r, e.outputs.get());
  std::fputs(rt::TimingJson(r.timing, extra).c_str(), stdout);
  return ExitCode(r);
}

Registrar host_command{
    "host",
    "Run the tracking loop in real time: stick from LCM, a file or the pilot; state and setpoints "
    "out over LCM (and Fast DDS)",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<HostOptions>();
      o->run.AddOptions(sub);
      sub.get_option("--condition")->required(false);  // not with --motion; checked in CheckRunFlags
      sub.add_option("--stick", o->stick,
                     "lcm (CYBERCUE_STICK), dds (rt/cybercue/stick, DDS Security), pilot, or a stick CSV (t,u); "
                     "required unless --motion");
      sub.add_option("--motion", o->motion,
                     "Fly a live flight model instead of the roll task: fgnetfdm://ADDR:PORT (FlightGear/JSBSim), "
                     "xplane://ADDR:PORT (X-Plane DATA), lcm (aircraft_motion_t on CYBERCUE_AIRCRAFT_MOTION) or dds "
                     "(AircraftMotion on rt/cybercue/aircraft_motion, --dds-domain, --dds-loopback); --washout is then "
                     "the chain (default classical)");
      sub.add_option("--motion-timeout-ms", o->motion_timeout_ms,
                     "Live motion stale after this long without a valid sample (default 100)");
      sub.add_option("--motion-fade-s", o->motion_fade_s,
                     "A stale motion fades to neutral over this long (default 0.5)");
      sub.add_option("--motion-loss-s", o->motion_loss_s,
                     "Seconds stale after the fade before the fault motion_lost (default 2)");
      sub.add_option("--motion-wait-s", o->motion_wait_s,
                     "Seconds after the engage to wait for the first valid sample (default 60)");
      sub.add_option("--duration", o->duration, "Seconds of tracking run (default: the task file's)");
      sub.add_option("--rate", o->rate, "Tick rate, Hz, up to 1000 (default: the task file's sample_rate_hz)");
      sub.add_option("--lcm-url", o->lcm_url, std::string("LCM provider URL (default ") + kDefaultLcmUrl + ")");
      sub.add_flag("--dds", o->dds, "Also publish rt/cybercue/state and rt/cybercue/setpoints over Fast DDS");
      sub.add_option("--dds-domain", o->dds_domain, "DDS domain id (default 0)");
      sub.add_flag("--dds-loopback", o->dds_loopback, "Restrict DDS to UDPv4 on 127.0.0.1");
      sub.add_option("--dds-security", o->dds_security,
                     "With --stick dds: folder with ca_cert.pem, governance.p7s and this identity's files "
                     "(scripts/make-dds-security.sh)");
      sub.add_option("--dds-identity", o->dds_identity,
                     "With --stick dds: identity name in --dds-security (default host)");
      sub.add_option("--dds-wait-readers", o->dds_wait_readers,
                     "Before the run, wait up to 10 s for this many DDS readers on each topic (default 0)");
      sub.add_option("--log", o->log, "LCM event log of every channel (lcm-logger format)");
      sub.add_option("--csv", o->csv, "Run CSV, the same columns as replay");
      sub.add_option("--timing-out", o->timing_out, "Timing summary JSON");
      sub.add_option("--stick-timeout-ms", o->stick_timeout_ms,
                     "Stick stale after this long without a valid sample (default 100)");
      sub.add_option("--stick-fade-s", o->stick_fade_s, "A stale stick fades to 0 over this long (default 0.5)");
      sub.add_option("--stick-loss", o->stick_loss,
                     "A stick stale or invalid for --stick-loss-s after its fade: park (a fault, the "
                     "default) or hold_zero (fly on with u = 0)")
          ->check(CLI::IsMember({"park", "hold_zero"}))
          ->capture_default_str();
      sub.add_option("--stick-loss-s", o->stick_loss_s, "Seconds after the fade before --stick-loss acts (default 2)");
      sub.add_option("--second-stick-s", o->second_stick_s,
                     "A second stick publisher persisting this long is a fault (default 0.5)");
      sub.add_option("--overrun-fault-count", o->overrun_fault_count,
                     "This many consecutive overruns are a fault (default 10)");
      o->pilot.AddOptions(sub, "With --stick pilot: ");
      sub.add_flag("--no-platform", o->no_platform,
                   "No platform attached: no engage/park ramps, setpoints published as zero with the no-platform bit");
      sub.add_option("--platform-out", o->platform_out,
                     "Drive a motion base or rig beside LCM/DDS (repeatable): "
                     "moog6dof2000e://ADDR[:PORT]?heave=e11|e16[&bind=PORT] (the default --platform is then "
                     "config/platform/moog-6dof2000e.yaml), serial://DEVICE?format=FILE[&baud=N], "
                     "udp://ADDR:PORT?format=FILE (docs/platforms.md)");
      sub.add_option(
          "--platform-engage-timeout-s", o->platform_params.engage_timeout_s,
          "A Moog base not ENGAGED this long after ENGAGE is the fault platform_engage_timeout (default 20)");
      sub.add_option("--platform-park-timeout-s", o->platform_params.park_timeout_s,
                     "Longest wait for a Moog base to report IDLE after PARK (or settled after a fault) "
                     "before the host exits (default 30)");
      sub.add_option("--platform-feedback-timeout-s", o->platform_params.feedback_timeout_s,
                     "No feedback from a Moog base this long while commanding is the fault "
                     "platform_feedback_lost (default 0.5)");
      AddRtFlags(sub, o->rt);
      return [o] { return RunHostCommand(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
