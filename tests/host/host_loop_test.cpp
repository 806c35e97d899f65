// host::RunHost in-process: the state machine, every fault and its safe park,
// with fake transports (sinks), memq:// LCM and a fast clock where no
// platform can listen. The checks are independent of the loop's own: every
// published setpoint is re-checked against the platform file's stroke and
// speed, rows are compared with the offline driver, and park times are
// bounded from the platform parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <csignal>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "cybercue/config/chain_file.h"
#include "cybercue/error.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/task/run_loop.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"

namespace cybercue::host {
namespace {

namespace st = transport::status;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Slack of the independent setpoint re-check (rounding of |a - b| <= v dt).
constexpr double kLegTol = 1e-9;  // m

RunSetup LoadRun(const std::string& condition = "k1-w0.5") { return ResolveRun("", condition); }

// Everything the fake transports saw, in publish order.
struct Capture {
  std::mutex m;
  std::vector<transport::SetpointsMsg> sp;
  std::vector<transport::StateMsg> state;
  std::atomic<bool> fail_from_now{false};
  void Attach(HostIo& io) {
    io.setpoints_sink = [this](const transport::SetpointsMsg& s) {
      std::lock_guard<std::mutex> l(m);
      sp.push_back(s);
      return !fail_from_now.load();
    };
    io.state_sink = [this](const transport::StateMsg& s) {
      std::lock_guard<std::mutex> l(m);
      state.push_back(s);
      return !fail_from_now.load();
    };
  }
};

// The setup most tests share: a run of `condition` on the fast clock (no bus,
// so nothing can reach a platform) unless the test turns it off, a simulated
// pilot (noise on) with `seed`, the fake transports, and a stop flag. A test
// changes p or io, then Run()s.
struct LoopRun {
  explicit LoopRun(int64_t run_ticks, const std::string& condition = "k1-w0.5", uint64_t seed = 2)
      : s(LoadRun(condition)), pilot(MakePilot(s, "", seed, true)) {
    p.run_ticks = run_ticks;
    p.fast_clock = true;
    cap.Attach(io);
    io.source = pilot.get();
    io.stop = &stop;
  }
  HostResult Run() { return RunHost(s, p, io); }
  RunSetup s;
  std::unique_ptr<pilot::SimulatedPilot> pilot;
  HostParams p;
  std::atomic<int> stop{0};
  HostIo io;
  Capture cap;
};

// Independent of the loop: every published leg setpoint within [min, max]
// and within leg_speed_max * dt of the previous one (the first one of the
// settled position's legs). Returns the number of violations.
int Violations(const RunSetup& s, const std::vector<transport::SetpointsMsg>& sp) {
  const auto& g = s.motion.platform.geometry;
  platform::StewartPlatform plat(g);
  platform::Legs prev = plat.InverseKinematics(plat.park_pose());
  const double step = g.leg_speed_max * s.cfg.task.dt + kLegTol;
  int bad = 0;
  for (const auto& m : sp) {
    for (int i = 0; i < 6; ++i) {
      const double l = m.length[i];
      if (!std::isfinite(l) || l < g.leg_min - kLegTol || l > g.leg_max + kLegTol || std::abs(l - prev[i]) > step)
        ++bad;
      prev[i] = l;
    }
  }
  return bad;
}

// An upper bound on the ticks of a park (two straight segments, each at most
// the whole stroke at the ramps' leg speed with the ramp law's margins, or
// its minimum duration), from the platform parameters alone.
int64_t ParkTicksBound(const RunSetup& s) {
  const auto& c = s.motion.platform;
  const double stroke = c.geometry.leg_max - c.geometry.leg_min;
  const double seg = std::max(c.ramp.min_duration_s, 1.1 * 1.875 * stroke / c.ramp.leg_speed);
  return static_cast<int64_t>(std::ceil(2.0 * seg / s.cfg.task.dt)) + 4;
}

bool Settled(const RunSetup& s, const transport::SetpointsMsg& m) {
  platform::StewartPlatform plat(s.motion.platform.geometry);
  const platform::Legs l = plat.InverseKinematics(plat.park_pose());
  for (int i = 0; i < 6; ++i)
    if (std::abs(m.length[i] - l[i]) > 1e-9) return false;
  return true;
}

TEST(HostLoop, NormalRunEqualsOfflineAndParks) {
  RunSetup s = LoadRun();
  auto pilot = MakePilot(s, "", 7, true);
  HostParams p;
  p.run_ticks = 300;
  p.fast_clock = true;  // no bus: nothing can reach a platform
  HostIo io;
  Capture cap;
  cap.Attach(io);
  io.source = pilot.get();
  const HostResult r = RunHost(s, p, io);
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.fault, FaultCode::kNone);
  EXPECT_EQ(r.final_state, HostState::kParked);
  ASSERT_EQ(r.rows.size(), 300u);

  // The offline driver with the same pilot and seed: the same rows, bit for bit.
  task::RollTrackingTask task(s.cfg.task, s.condition, s.motion);
  auto pilot2 = MakePilot(s, "", 7, true);
  const auto off = task::RunOffline(task, *pilot2, 300);
  for (size_t k = 0; k < off.size(); ++k) {
    ASSERT_EQ(r.rows[k].e, off[k].e) << k;
    ASSERT_EQ(r.rows[k].u, off[k].u) << k;
    ASSERT_EQ(r.rows[k].phi_w, off[k].phi_w) << k;
    for (int i = 0; i < 6; ++i) ASSERT_EQ(r.rows[k].legs[i], off[k].legs[i]) << k;
  }
  double e2 = 0;
  for (const auto& row : off) e2 += row.e * row.e;
  EXPECT_DOUBLE_EQ(r.rms_e, std::sqrt(e2 / 300.0));

  EXPECT_EQ(Violations(s, cap.sp), 0);
  ASSERT_FALSE(cap.sp.empty());
  EXPECT_TRUE(cap.sp.back().status & st::kParked);
  EXPECT_TRUE(Settled(s, cap.sp.back()));
  EXPECT_EQ(cap.state.size(), 300u);
  for (const auto& m : cap.sp) EXPECT_EQ(m.fault, 0);
}

TEST(HostLoop, FastClockRefusedWhereAPlatformCouldListen) {
  RunSetup s = LoadRun();
  auto pilot = MakePilot(s, "", 1, true);
  HostParams p;
  p.run_ticks = 10;
  p.fast_clock = true;
  transport::LcmBus net("udpm://239.255.76.67:7667?ttl=0");
  HostIo io;
  io.bus = &net;
  io.source = pilot.get();
  EXPECT_THROW(RunHost(s, p, io), InputError);
  p.platform_on = false;  // no platform: allowed
  EXPECT_NO_THROW(RunHost(s, p, io));
}

// ---- Fault injection: one case per fault the task or motion side can raise.
enum class Inject { kNan, kLegRange, kLegSpeed, kGate, kKinematics };
struct FaultCase {
  const char* name;
  Inject what;
  FaultCode expect;
  bool row_kept;  // the faulty tick's row is itself good (kept in the CSV)
};

struct InjectCtx {
  Inject what;
  int64_t at = 100;  // run tick
  const std::atomic<int>* stop_flag = nullptr;
  std::atomic<int>* set_stop = nullptr;
  int64_t stop_at = -1;
};

void DoInject(void* c, HostState, int64_t, int64_t run_k, task::RunRow& row, InjectedFaults& f) noexcept {
  auto* x = static_cast<InjectCtx*>(c);
  if (x->set_stop && run_k == x->stop_at) x->set_stop->store(SIGTERM);
  if (run_k != x->at) return;
  switch (x->what) {
    case Inject::kNan:
      row.phi = std::numeric_limits<double>::quiet_NaN();
      break;
    case Inject::kLegRange:
      row.legs[2] = 99.0;
      break;
    case Inject::kLegSpeed:
      row.legs[4] += 0.05;
      break;  // 5 cm in one tick: 5 m/s
    case Inject::kGate:
      f.gate_hold = true;
      break;
    case Inject::kKinematics:
      f.kinematics = true;
      break;
  }
}

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.name; }

class FaultTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultTest, SafeParkFromTheLastGoodSetpoint) {
  const FaultCase& c = GetParam();
  LoopRun f(2000, "one-to-one", 3);
  const RunSetup& s = f.s;
  const Capture& cap = f.cap;
  InjectCtx ctx{c.what};
  f.io.inject = DoInject;
  f.io.inject_ctx = &ctx;
  const HostResult r = f.Run();

  EXPECT_EQ(r.fault, c.expect) << FaultName(r.fault);
  EXPECT_EQ(r.final_state, HostState::kFaulted);
  EXPECT_FALSE(r.completed);
  // Every tick up to the fault is kept, the faulty one only when its row is good.
  EXPECT_EQ(r.rows.size(), static_cast<size_t>(ctx.at + (c.row_kept ? 1 : 0)));
  EXPECT_EQ(cap.state.size(), r.rows.size());
  for (size_t k = 0; k < r.rows.size(); ++k) EXPECT_TRUE(std::isfinite(r.rows[k].e));

  // No published setpoint is ever out of range or too fast, on any tick.
  EXPECT_EQ(Violations(s, cap.sp), 0);
  // Find the fault on the wire: status and code from there on.
  size_t first = cap.sp.size();
  for (size_t i = 0; i < cap.sp.size(); ++i)
    if (cap.sp[i].fault != 0) {
      first = i;
      break;
    }
  ASSERT_LT(first, cap.sp.size());
  for (size_t i = first; i < cap.sp.size(); ++i) {
    EXPECT_EQ(cap.sp[i].fault, static_cast<int32_t>(c.expect));
    EXPECT_TRUE(cap.sp[i].status & st::kFault) << i;
  }
  EXPECT_TRUE(cap.sp.back().status & st::kFaulted);
  EXPECT_TRUE(cap.sp.back().status & st::kParked);
  EXPECT_TRUE(Settled(s, cap.sp.back()));
  // The safe park completes within the ramp's time.
  EXPECT_LE(static_cast<int64_t>(cap.sp.size() - first), ParkTicksBound(s));
  // The bad setpoint itself was never published: the tick published the
  // previous one again.
  if (c.what == Inject::kLegRange || c.what == Inject::kLegSpeed) {
    for (int i = 0; i < 6; ++i) EXPECT_EQ(cap.sp[first].length[i], cap.sp[first - 1].length[i]);
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultTest,
                         ::testing::Values(FaultCase{"nan", Inject::kNan, FaultCode::kTaskNonFinite, false},
                                           FaultCase{"leg_range", Inject::kLegRange, FaultCode::kSetpointRange, false},
                                           FaultCase{"leg_speed", Inject::kLegSpeed, FaultCode::kSetpointRange, false},
                                           FaultCase{"gate", Inject::kGate, FaultCode::kLimiterGate, true},
                                           FaultCase{"kinematics", Inject::kKinematics, FaultCode::kKinematics, true}),
                         [](const auto& info) { return std::string(info.param.name); });

// An MPC chain whose solver cannot converge (one iteration, a tolerance no
// iteration meets) falls back to its shifted plan on every tick with input;
// after solver.fault_ticks of them in a row the host faults with the
// planner's own code and parks safely from the last good setpoint. The same
// run with the shipped solver settings completes without a fault.
TEST(HostLoop, PersistentMpcFallbackIsTheWashoutPlannerFault) {
  constexpr int kFaultTicks = 25;
  mpc::RegisterMpcChainType();
  const washout::ChainSpec shipped = config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/mpc.yaml");
  mpc::MpcSpec spec = static_cast<const mpc::MpcFactory&>(*shipped.stage).spec();
  spec.max_iter = 1;
  spec.eps_abs = 1e-14;
  spec.fault_ticks = kFaultTicks;
  washout::ChainSpec capped = shipped;
  capped.stage = std::make_shared<mpc::MpcFactory>(spec);

  LoopRun f(1500, "one-to-one", 3);
  f.s.motion.chain = capped;
  const HostResult r = f.Run();
  EXPECT_EQ(r.fault, FaultCode::kWashoutPlanner) << FaultName(r.fault);
  EXPECT_STREQ(FaultName(FaultCode::kWashoutPlanner), "washout_planner");
  EXPECT_EQ(r.final_state, HostState::kFaulted);
  EXPECT_FALSE(r.completed);
  // Not before fault_ticks run ticks (each fallback is one tick).
  EXPECT_GE(r.rows.size(), static_cast<size_t>(kFaultTicks));
  EXPECT_LT(r.rows.size(), 1500u);
  const auto& cap = f.cap;
  EXPECT_EQ(Violations(f.s, cap.sp), 0);
  size_t first = cap.sp.size();
  for (size_t i = 0; i < cap.sp.size(); ++i)
    if (cap.sp[i].fault != 0) {
      first = i;
      break;
    }
  ASSERT_LT(first, cap.sp.size());
  for (size_t i = first; i < cap.sp.size(); ++i)
    EXPECT_EQ(cap.sp[i].fault, static_cast<int32_t>(FaultCode::kWashoutPlanner)) << i;
  EXPECT_TRUE(cap.sp.back().status & st::kParked);
  EXPECT_TRUE(Settled(f.s, cap.sp.back()));
  EXPECT_LE(static_cast<int64_t>(cap.sp.size() - first), ParkTicksBound(f.s));
  // Reported in the timing JSON: every run tick up to the fault fell back.
  EXPECT_GE(r.washout_fallbacks, kFaultTicks);
  EXPECT_LE(r.washout_fallbacks, static_cast<int64_t>(r.rows.size()));
  EXPECT_NE(r.timing_extra.find("\"washout_fallbacks\": " + std::to_string(r.washout_fallbacks)), std::string::npos);

  LoopRun ok(1500, "one-to-one", 3);
  ok.s.motion.chain = shipped;
  const HostResult good = ok.Run();
  EXPECT_EQ(good.fault, FaultCode::kNone) << FaultName(good.fault);
  EXPECT_TRUE(good.completed);
  EXPECT_EQ(Violations(ok.s, ok.cap.sp), 0);
  // limited_ticks counts the run rows the limiter changed.
  int64_t limited = 0;
  for (const auto& row : good.rows) limited += row.limited ? 1 : 0;
  EXPECT_EQ(good.limited_ticks, limited);
  // The shipped MPC plans inside the platform's limits on the seed's task:
  // the limiter stays idle and every solve converges.
  EXPECT_EQ(good.limited_ticks, 0);
  EXPECT_EQ(good.washout_fallbacks, 0);
}

// An unstable aircraft is legal; a run that diverges is a fault.
TEST(HostLoop, DivergingAircraftFaults) {
  RunSetup s = LoadRun("one-to-one");
  s.cfg.task.aircraft_tf = {{1.0}, {1.0, -60.0}};  // e^{60 t}: overflows in ~12 s
  s.cfg.task.integrator.kind = aircraft::IntegratorKind::kExact;
  HostParams p;
  p.run_ticks = 3000;
  p.fast_clock = true;
  HostIo io;
  Capture cap;
  cap.Attach(io);
  auto pilot = MakePilot(s, "", 1, false);
  io.source = pilot.get();
  const HostResult r = RunHost(s, p, io);
  // Whichever check sees the divergence first: a non-finite value, the
  // integrator, the limiter's gate, or a setpoint pose no hexapod can hold.
  EXPECT_TRUE(r.fault == FaultCode::kTaskNonFinite || r.fault == FaultCode::kIntegrator ||
              r.fault == FaultCode::kLimiterGate || r.fault == FaultCode::kSetpointRange)
      << FaultName(r.fault);
  EXPECT_LT(r.run_ticks, 3000);
  EXPECT_EQ(Violations(s, cap.sp), 0);
  EXPECT_TRUE(cap.sp.back().status & st::kFaulted);
  EXPECT_TRUE(Settled(s, cap.sp.back()));
}

// SIGTERM during a fault park: the fault park goes on, ends parked, faulted.
TEST(HostLoop, StopDuringFaultParkStillParks) {
  LoopRun f(1000);
  InjectCtx ctx{Inject::kNan};
  ctx.at = 50;
  ctx.set_stop = &f.stop;
  ctx.stop_at = 50;  // the same tick
  f.io.inject = DoInject;
  f.io.inject_ctx = &ctx;
  const HostResult r = f.Run();
  EXPECT_EQ(r.fault, FaultCode::kTaskNonFinite);
  EXPECT_EQ(r.final_state, HostState::kFaulted);
  EXPECT_EQ(Violations(f.s, f.cap.sp), 0);
  EXPECT_TRUE(Settled(f.s, f.cap.sp.back()));
}

// A fault during a SIGTERM park: re-planned from the last good setpoint,
// still ends parked.
struct ParkFaultCtx {
  std::atomic<int>* stop;
  int parking_ticks = 0;
};
void FaultWhileParking(void* c, HostState state, int64_t, int64_t run_k, task::RunRow&, InjectedFaults& f) noexcept {
  auto* x = static_cast<ParkFaultCtx*>(c);
  if (run_k == 80) x->stop->store(SIGTERM);
  if (state == HostState::kParking && ++x->parking_ticks == 30) f.gate_hold = true;
}
TEST(HostLoop, FaultDuringSignalParkStillParks) {
  LoopRun f(1000, "one-to-one");
  ParkFaultCtx ctx{&f.stop};
  f.io.inject = FaultWhileParking;
  f.io.inject_ctx = &ctx;
  const HostResult r = f.Run();
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.fault, FaultCode::kLimiterGate);
  EXPECT_EQ(r.final_state, HostState::kFaulted);
  EXPECT_EQ(r.rows.size(), 81u);
  EXPECT_EQ(Violations(f.s, f.cap.sp), 0);
  EXPECT_TRUE(Settled(f.s, f.cap.sp.back()));
}

// The safe path itself failing: a corrupted ramp setpoint is never published;
// the last good one is held and the fault latched.
void CorruptRamp(void* c, HostState state, int64_t, int64_t run_k, task::RunRow& row, InjectedFaults&) noexcept {
  auto* stop = static_cast<std::atomic<int>*>(c);
  if (run_k == 40) stop->store(SIGTERM);
  if (state == HostState::kParking) row.legs[0] = std::numeric_limits<double>::infinity();
}
TEST(HostLoop, FailingParkRampHoldsAndLatches) {
  LoopRun f(1000);
  f.io.inject = CorruptRamp;
  f.io.inject_ctx = &f.stop;
  const HostResult r = f.Run();
  const Capture& cap = f.cap;
  EXPECT_EQ(r.fault, FaultCode::kParkRamp);
  EXPECT_EQ(r.final_state, HostState::kFaulted);
  EXPECT_EQ(Violations(f.s, cap.sp), 0);
  ASSERT_GE(cap.sp.size(), 2u);
  const auto& a = cap.sp[cap.sp.size() - 1];
  const auto& b = cap.sp[cap.sp.size() - 2];
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a.length[i], b.length[i]);  // held
  EXPECT_TRUE(a.status & st::kFaulted);
}

// A transport that stalls: the writer queue fills (fast clock, which fills
// it in a fraction of a second), a fault. The fast clock would wait for the
// writer (FastClockWaitsForASlowWriter, below); no wait is what real time does.
TEST(HostLoop, WriterQueueFullFaults) {
  RunSetup s = LoadRun();
  auto pilot = MakePilot(s, "", 2, true);
  HostParams p;
  p.run_ticks = 30000;
  p.fast_clock = true;
  p.fast_clock_writer_wait_s = 0.0;
  HostIo io;
  io.source = pilot.get();
  std::atomic<bool> release{false};
  std::vector<transport::SetpointsMsg> sp;
  io.setpoints_sink = [&](const transport::SetpointsMsg& m) {
    sp.push_back(m);
    while (sp.size() == 10 && !release.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return true;
  };
  std::thread releaser([&] {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    release = true;
  });
  const HostResult r = RunHost(s, p, io);
  releaser.join();
  EXPECT_EQ(r.fault, FaultCode::kWriterQueue);
  EXPECT_GT(r.dropped, 0);
  EXPECT_EQ(r.final_state, HostState::kFaulted);
  EXPECT_LT(r.run_ticks, 30000);
}

// Publish errors that last longer than publish_error_s (real clock). The
// sinks fail from run tick kFailFromTick on, set by the tick's own hook, so
// the count does not depend on how fast the host started on a loaded machine;
// the hook also stamps every run tick, so the time from the first failing tick
// to the fault is measured, not inferred from a tick count (stalls skip
// deadlines: rt_loop.h).
constexpr int64_t kFailFromTick = 50;
constexpr int64_t kPublishRunTicks = 300;
constexpr int64_t kTickNs = 10'000'000;
struct PublishFailure {
  Capture* cap = nullptr;
  std::array<int64_t, kPublishRunTicks> tick_ns{};  // MonotonicNs of each run tick
};
void FailPublishFromTick(void* ctx, HostState, int64_t, int64_t run_k, task::RunRow&, InjectedFaults&) noexcept {
  auto* f = static_cast<PublishFailure*>(ctx);
  if (run_k < 0 || run_k >= kPublishRunTicks) return;
  f->tick_ns[static_cast<size_t>(run_k)] = rt::MonotonicNs();
  if (run_k == kFailFromTick) f->cap->fail_from_now.store(true);
}
TEST(HostLoop, LastingPublishErrorsFault) {
  LoopRun run(kPublishRunTicks);
  run.p.fast_clock = false;  // publish_error_s is real time
  run.p.platform_on = false;
  const HostParams& p = run.p;
  PublishFailure f;
  f.cap = &run.cap;
  run.io.inject = FailPublishFromTick;
  run.io.inject_ctx = &f;
  const HostResult r = run.Run();
  EXPECT_EQ(r.fault, FaultCode::kPublish);
  EXPECT_GT(r.publish_errors, 0);
  ASSERT_GT(r.run_ticks, kFailFromTick);  // no fault before the errors began
  ASSERT_LT(r.run_ticks, kPublishRunTicks);
  // It took the allowed publish_error_s to fault: from the first failing tick
  // to the last run tick, less two ticks of granularity (the errors are seen
  // on the writer thread, the fault in a later tick).
  const int64_t elapsed_ns = f.tick_ns[static_cast<size_t>(r.run_ticks - 1)] - f.tick_ns[kFailFromTick];
  EXPECT_GE(elapsed_ns, std::llround(p.publish_error_s * 1e9) - 2 * kTickNs) << r.run_ticks;
}

// The fast clock has no deadline, and its ticks outrun any writer: a writer
// that falls behind makes the tick wait for room instead of faulting
// writer_queue_full, and no record is lost. Here the writer's first state
// publish blocks until the run has passed tick 8000, then 0.5 s more, so the
// 8192-record queue fills (CI once saw a fast-clock session fault so, under
// ASan with a build beside it).
constexpr int64_t kSlowWriterRunTicks = 9000;
constexpr int64_t kSlowWriterUntilTick = 8000;
struct SlowWriter {
  std::atomic<int64_t> run_k{-1};
};
void NoteRunTick(void* ctx, HostState, int64_t, int64_t run_k, task::RunRow&, InjectedFaults&) noexcept {
  static_cast<SlowWriter*>(ctx)->run_k.store(run_k, std::memory_order_relaxed);
}
TEST(HostLoop, FastClockWaitsForASlowWriter) {
  LoopRun run(kSlowWriterRunTicks);
  run.p.platform_on = false;
  const RunSetup& s = run.s;
  const HostParams& p = run.p;
  HostIo& io = run.io;
  SlowWriter w;
  io.inject = NoteRunTick;
  io.inject_ctx = &w;
  std::vector<int64_t> seqs;
  bool first = true;
  io.state_sink = [&](const transport::StateMsg& m) {  // the writer thread
    if (first) {
      first = false;
      const auto guard = std::chrono::steady_clock::now() + std::chrono::seconds(30);  // hang guard
      while (w.run_k.load(std::memory_order_relaxed) < kSlowWriterUntilTick && std::chrono::steady_clock::now() < guard)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    seqs.push_back(m.seq);
    return true;
  };
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), 1e9}) {
    HostParams q = p;
    q.fast_clock_writer_wait_s = bad;
    EXPECT_THROW(RunHost(s, q, io), InputError) << bad;  // checked before anything runs
  }
  const HostResult r = run.Run();
  EXPECT_EQ(r.fault, FaultCode::kNone) << FaultName(r.fault);
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.dropped, 0);
  EXPECT_GT(r.writer_waits, 0) << "the queue never filled: the test shows nothing";
  EXPECT_NE(r.timing_extra.find("\"writer_waits\": " + std::to_string(r.writer_waits)), std::string::npos);
  // Every run tick's state, once, in order (the writer thread has joined).
  ASSERT_GE(seqs.size(), static_cast<size_t>(kSlowWriterRunTicks));
  for (int64_t k = 0; k < kSlowWriterRunTicks; ++k) ASSERT_EQ(seqs[static_cast<size_t>(k)], k);
}

// Overruns: a tick that takes 15 ms at 100 Hz, ten in a row, faults.
void SlowTicks(void*, HostState, int64_t, int64_t run_k, task::RunRow&, InjectedFaults&) noexcept {
  if (run_k >= 20) {
    const int64_t until = rt::MonotonicNs() + 15'000'000;
    while (rt::MonotonicNs() < until) {
    }
  }
}
TEST(HostLoop, ConsecutiveOverrunsFault) {
  RunSetup s = LoadRun();
  auto pilot = MakePilot(s, "", 2, true);
  HostParams p;
  p.run_ticks = 200;
  p.platform_on = false;
  HostIo io;
  io.source = pilot.get();
  io.inject = SlowTicks;
  Capture cap;
  cap.Attach(io);
  const HostResult r = RunHost(s, p, io);
  EXPECT_EQ(r.fault, FaultCode::kOverruns);
  // Normally tick 30 (the 10th overrun flag is on tick 30); a late tick of a
  // loaded machine just before tick 20 starts the streak early, so the bound
  // is only: after the slow ticks began, and not long after ten of them.
  EXPECT_GT(r.run_ticks, 20);
  EXPECT_LE(r.run_ticks, 40);
  // The fault came on the tick that carried the overrun_fault_count-th
  // consecutive overrun flag: that tick and the ones before it all have it.
  std::lock_guard<std::mutex> l(cap.m);
  const auto first_fault = std::find_if(cap.sp.begin(), cap.sp.end(), [](const auto& m) { return m.fault != 0; });
  ASSERT_NE(first_fault, cap.sp.end());
  EXPECT_EQ(first_fault->fault, static_cast<int32_t>(FaultCode::kOverruns));
  ASSERT_GE(first_fault - cap.sp.begin(), p.overrun_fault_count - 1);
  for (auto it = first_fault - (p.overrun_fault_count - 1); it <= first_fault; ++it)
    EXPECT_TRUE(it->status & st::kOverrun) << "setpoint " << (it - cap.sp.begin());
  if (first_fault - cap.sp.begin() >= p.overrun_fault_count)
    EXPECT_FALSE((first_fault - p.overrun_fault_count)->status & st::kOverrun) << "the streak was longer";
}

// ---- The live stick over memq:// (real clock).
transport::StickMsg Stick(int64_t id, int64_t seq, double u_deg, int32_t flags = 0) {
  transport::StickMsg m;
  m.utime = rt::RealtimeUs();
  m.seq = seq;
  m.u = u_deg;
  m.publisher_id = id;
  m.session_nonce = id * 7;
  m.flags = flags;
  return m;
}

TEST(HostLoop, StickLostParks) {
  RunSetup s = LoadRun();
  transport::LcmBus bus("memq://");
  HostParams p;
  p.run_ticks = 2000;
  p.stick_guard.fade_time = 0.1;
  p.stick_loss_s = 0.2;
  HostIo io;
  Capture cap;
  cap.Attach(io);
  io.bus = &bus;
  io.live_stick = true;
  // A stick that sends through the engage ramp and the first kPluggedRunTicks
  // run ticks (counted from the published state, so not from a start time
  // that a slow start on a loaded machine would eat into), then is unplugged
  // (invalid samples).
  constexpr size_t kPluggedRunTicks = 50;
  std::atomic<bool> done{false};
  std::thread stick([&] {
    int64_t seq = 0;
    while (!done) {
      bool plugged;
      {
        std::lock_guard<std::mutex> l(cap.m);
        plugged = cap.state.size() < kPluggedRunTicks;
      }
      bus.Publish(Stick(5, seq++, plugged ? 2.0 : 0.0, plugged ? 0 : transport::stick_flags::kInvalid));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const HostResult r = RunHost(s, p, io);
  done = true;
  stick.join();
  EXPECT_EQ(r.fault, FaultCode::kStickLost);
  EXPECT_GT(r.stick.invalid, 0);
  EXPECT_EQ(Violations(s, cap.sp), 0);
  EXPECT_TRUE(Settled(s, cap.sp.back()));
  // Before the fault: invalid + stale bits, and u faded to 0.
  bool saw_invalid = false;
  for (const auto& m : cap.sp) saw_invalid |= (m.status & st::kStickInvalid) && (m.status & st::kStickStale);
  EXPECT_TRUE(saw_invalid);
  ASSERT_FALSE(r.rows.empty());
  EXPECT_EQ(r.rows.back().u, 0.0);
  bool saw_valid = false;
  for (const auto& row : r.rows) saw_valid |= std::abs(row.u - 2.0 * kDeg) < 1e-12;
  EXPECT_TRUE(saw_valid);
}

TEST(HostLoop, StickLossHoldZeroFliesOn) {
  RunSetup s = LoadRun();
  transport::LcmBus bus("memq://");
  HostParams p;
  p.run_ticks = 100;
  p.platform_on = false;
  p.stick_guard.fade_time = 0.1;
  p.stick_loss_s = 0.1;
  p.stick_loss = StickLossAction::kHoldZero;
  HostIo io;
  io.bus = &bus;
  io.live_stick = true;  // nobody publishes
  const HostResult r = RunHost(s, p, io);
  EXPECT_EQ(r.fault, FaultCode::kNone);
  EXPECT_TRUE(r.completed);
  for (const auto& row : r.rows) EXPECT_EQ(row.u, 0.0);
}

// Only the first publisher moves the platform; a second one is rejected and
// counted, and faults when it persists.
struct TwoSticks {
  transport::LcmBus& bus;
  std::atomic<bool> done{false};
  int64_t rogue_ms_from = 0, rogue_ms_to = 0;  // ms after start
  void Run() {
    int64_t seq = 0, rseq = 1000;
    const int64_t t0 = rt::MonotonicNs();
    while (!done) {
      const int64_t ms = (rt::MonotonicNs() - t0) / 1'000'000;
      bus.Publish(Stick(11, seq++, 1.0));
      if (ms >= rogue_ms_from && ms < rogue_ms_to) bus.Publish(Stick(99, rseq++, -5.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
};

// A run of run_ticks (no platform) with the cockpit's stream throughout and a
// rogue stream over [from_ms, to_ms) after the start.
HostResult RunWithRogue(int64_t run_ticks, int64_t from_ms, int64_t to_ms) {
  RunSetup s = LoadRun();
  transport::LcmBus bus("memq://");
  HostParams p;
  p.run_ticks = run_ticks;
  p.platform_on = false;
  HostIo io;
  io.bus = &bus;
  io.live_stick = true;
  TwoSticks sticks{bus};
  sticks.rogue_ms_from = from_ms;
  sticks.rogue_ms_to = to_ms;
  std::thread t([&] { sticks.Run(); });
  HostResult r = RunHost(s, p, io);
  sticks.done = true;
  t.join();
  return r;
}

TEST(HostLoop, RogueStickPersistingFaults) {
  const HostResult r = RunWithRogue(400, 1000, 1000000);
  EXPECT_EQ(r.fault, FaultCode::kSecondStick);
  EXPECT_GT(r.stick.foreign, 50);
  for (const auto& row : r.rows) EXPECT_NE(row.u, -5.0 * kDeg);
}

TEST(HostLoop, ShortRogueBurstIsRejectedNotFatal) {
  const HostResult r = RunWithRogue(300, 1000, 1200);  // 0.2 s < second_stick_s
  EXPECT_EQ(r.fault, FaultCode::kNone);
  EXPECT_TRUE(r.completed);
  EXPECT_GT(r.stick.foreign, 10);
  for (const auto& row : r.rows) EXPECT_NE(row.u, -5.0 * kDeg);
}

// ---- Property: whatever faults happen, in whatever order, every published
// leg setpoint stays within stroke and speed, and the platform ends settled.
struct RandomCtx {
  std::mt19937_64 rng;
  double p_fault = 0.0;
  std::atomic<int>* stop = nullptr;
  bool ramp_corrupted = false;  // a park ramp's own setpoint was corrupted
};
void RandomFaults(void* c, HostState state, int64_t, int64_t, task::RunRow& row, InjectedFaults& f) noexcept {
  auto* x = static_cast<RandomCtx*>(c);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  if (u01(x->rng) >= x->p_fault) return;
  const auto kind = x->rng() % 8;
  if ((state == HostState::kParking || state == HostState::kFault) && ((kind >= 1 && kind <= 3) || kind == 7))
    x->ramp_corrupted = true;
  switch (kind) {
    case 0:
      row.phi = std::numeric_limits<double>::quiet_NaN();
      break;
    case 1:
      row.legs[x->rng() % 6] += (u01(x->rng) - 0.5) * 0.2;
      break;
    case 2:
      row.legs[x->rng() % 6] = u01(x->rng) * 3.0;
      break;
    case 3:
      row.pose[x->rng() % 6] = std::numeric_limits<double>::infinity();
      break;
    case 4:
      f.gate_hold = true;
      break;
    case 5:
      f.kinematics = true;
      break;
    case 6:
      x->stop->store(SIGTERM);
      break;
    case 7:
      row.legs[x->rng() % 6] += 1e-6;
      break;  // small, maybe legal
  }
}
TEST(HostLoop, RandomFaultSequencesNeverPublishAnIllegalSetpoint) {
  RunSetup s = LoadRun("one-to-one");
  // Each run is one random fault sequence over ~300 ticks (engage, run, park).
  // ctest runs 2000 (~10 s); CYBERCUE_FAULT_RUNS=100000 runs the required 10^5
  // (docs/safety.md gives the time).
  const char* env = std::getenv("CYBERCUE_FAULT_RUNS");
  const int runs = env ? std::atoi(env) : 2000;
  int64_t sequences = 0;
  for (int i = 0; i < runs; ++i) {
    auto pilot = MakePilot(s, "", static_cast<uint64_t>(i), true);
    HostParams p;
    p.run_ticks = 60;
    p.fast_clock = true;
    std::atomic<int> stop{0};
    RandomCtx ctx{std::mt19937_64(static_cast<uint64_t>(1000 + i))};
    ctx.p_fault = 0.002 * (1 + i % 10);
    ctx.stop = &stop;
    HostIo io;
    Capture cap;
    cap.Attach(io);
    io.source = pilot.get();
    io.stop = &stop;
    io.inject = RandomFaults;
    io.inject_ctx = &ctx;
    const HostResult r = RunHost(s, p, io);
    ASSERT_EQ(Violations(s, cap.sp), 0) << "run " << i;
    // Ends settled and parked, unless the safe path itself was corrupted:
    // then the last good setpoint is held and the fault latched.
    const int32_t last = cap.sp.back().status;
    if (std::getenv("CYBERCUE_DUMP_RUN") && std::atoi(std::getenv("CYBERCUE_DUMP_RUN")) == i)
      for (size_t j = cap.sp.size() > 8 ? cap.sp.size() - 8 : 0; j < cap.sp.size(); ++j)
        std::fprintf(stderr, "sp %zu status %d fault %d l %.9f %.9f %.9f %.9f %.9f %.9f\n", j, cap.sp[j].status,
                     cap.sp[j].fault, cap.sp[j].length[0], cap.sp[j].length[1], cap.sp[j].length[2],
                     cap.sp[j].length[3], cap.sp[j].length[4], cap.sp[j].length[5]);
    if (!ctx.ramp_corrupted) {
      ASSERT_TRUE(last & st::kParked) << "run " << i << " " << FaultName(r.fault) << " " << StateName(r.final_state)
                                      << " status " << last << " tick " << r.fault_tick << " n " << cap.sp.size();
      ASSERT_TRUE(Settled(s, cap.sp.back())) << "run " << i << " " << FaultName(r.fault);
    } else {
      ASSERT_TRUE((last & st::kParked) || (last & st::kFaulted)) << "run " << i;
    }
    if (r.fault != FaultCode::kNone)
      ASSERT_TRUE(last & st::kFaulted) << "run " << i << " " << FaultName(r.fault) << " " << StateName(r.final_state)
                                       << " status " << last << " tick " << r.fault_tick;
    sequences += static_cast<int64_t>(cap.sp.size());
  }
  EXPECT_GT(sequences, runs * 250);  // setpoints checked: every run engaged and parked
}

}  // namespace
}  // namespace cybercue::host
