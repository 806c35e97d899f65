// The host's tick allocates nothing and locks nothing: operator new is counted per thread, and
// the count on the loop thread must not change from one tick to the next
// (measured between consecutive calls of the fault-injection hook, which runs
// inside every tick: so the window covers the whole loop apart from a few
// instructions). Engage, run and park ticks, with the simulated pilot and with
// a live stick over memq:// LCM, and through a fault's safe park. The writer thread may allocate; it is not
// counted.
#include "common/rt_counters.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/task_config.h"

#include "cybercue/host/host_loop.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/transport/lcm_bus.h"

using rt_counters::t_allocs;
using rt_counters::t_locks;

namespace cybercue::host {
namespace {

struct Counter {
  int64_t nan_at = -1;  // run tick at which to inject a NaN (a fault and its safe park)
  long long last = -1;
  long long ticks = 0;
  long long allocating_ticks = 0;
  long long last_locks = -1;
  long long locking_ticks = 0;
  long long states_seen[6] = {0, 0, 0, 0, 0, 0};
};

void Count(void* c, HostState state, int64_t, int64_t run_k, task::RunRow& row, InjectedFaults&) noexcept {
  auto* x = static_cast<Counter*>(c);
  if (run_k == x->nan_at) row.phi = __builtin_nan("");
  if (x->last >= 0 && t_allocs != x->last) ++x->allocating_ticks;
  x->last = t_allocs;
  if (x->last_locks >= 0 && t_locks != x->last_locks) ++x->locking_ticks;
  x->last_locks = t_locks;
  ++x->ticks;
  ++x->states_seen[static_cast<int>(state)];
}

// The counter itself must see an allocation on this thread (else the test
// could not fail).
TEST(TickAlloc, CounterSeesAllocations) {
  const long long before = t_allocs;
  int* volatile p = new int(3);  // volatile: the new/delete pair may not be elided
  delete p;
  EXPECT_EQ(t_allocs, before + 1);
}

TEST(TickAlloc, PilotRunEngageAndParkAllocateNothing) {
  RunSetup s = ResolveRun("", "k1-w0.5");
  auto pilot = MakePilot(s, "", 5, true);
  HostParams p;
  p.run_ticks = 500;
  p.fast_clock = true;  // no bus: nothing can reach a platform
  HostIo io;
  io.source = pilot.get();
  Counter c;
  io.inject = Count;
  io.inject_ctx = &c;
  const HostResult r = RunHost(s, p, io);
  ASSERT_TRUE(r.completed);
  EXPECT_GT(c.states_seen[static_cast<int>(HostState::kEngaging)], 10);
  EXPECT_EQ(c.states_seen[static_cast<int>(HostState::kRunning)], 500);
  EXPECT_GT(c.states_seen[static_cast<int>(HostState::kParking)], 10);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

TEST(TickAlloc, FaultAndSafeParkAllocateNothing) {
  RunSetup s = ResolveRun("", "one-to-one");
  auto pilot = MakePilot(s, "", 5, true);
  HostParams p;
  p.run_ticks = 500;
  p.fast_clock = true;
  HostIo io;
  io.source = pilot.get();
  Counter c;
  c.nan_at = 200;
  io.inject = Count;
  io.inject_ctx = &c;
  const HostResult r = RunHost(s, p, io);
  ASSERT_EQ(r.fault, FaultCode::kTaskNonFinite);
  EXPECT_GT(c.states_seen[static_cast<int>(HostState::kFault)], 10);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

TEST(TickAlloc, LiveStickAllocatesNothing) {
  RunSetup s = ResolveRun("", "one-to-one");
  transport::LcmBus bus("memq://");
  HostParams p;
  p.run_ticks = 400;
  p.fast_clock = true;  // memq://: private to this process
  HostIo io;
  io.bus = &bus;
  io.live_stick = true;  // nobody publishes: stale, faded, then (wall clock) maybe lost
  p.stick_loss = StickLossAction::kHoldZero;
  Counter c;
  io.inject = Count;
  io.inject_ctx = &c;
  const HostResult r = RunHost(s, p, io);
  EXPECT_EQ(r.fault, FaultCode::kNone);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

// A live motion source that produces a smooth manoeuvre every 0.2 ms (the
// receiver thread may allocate; it is not counted).
class FakeMotion final : public transport::MotionSource {
 public:
  const std::string& name() const override { return name_; }
  int Receive(int, transport::MotionSample* out, transport::PacketResult* r, uint32_t* v) override {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    const double t = 0.01 * static_cast<double>(k_++);
    transport::MotionSample s;
    s.fx = std::sin(t);
    s.fz = -9.80665 + 0.5 * std::sin(2.0 * t);
    s.q = 0.1 * std::cos(t);
    s.p = 0.05 * std::sin(3.0 * t);
    *out = s;
    *r = transport::PacketResult::kOk;
    *v = 24;
    return 1;
  }

 private:
  std::string name_ = "fake://";
  int64_t k_ = 0;
};

TEST(TickAlloc, LiveMotionAllocatesNothing) {
  RunSetup s = ResolveRun("", "one-to-one");
  const washout::ChainSpec chain = config::LoadChainSpec(config::DefaultConfigDir() + "/washout/classical.yaml");
  FakeMotion src;
  HostParams p;
  p.run_ticks = 400;
  p.fast_clock = true;  // no bus: nothing can reach a platform
  HostIo io;
  io.motion = &src;
  io.motion_chain = &chain;
  Counter c;
  io.inject = Count;
  io.inject_ctx = &c;
  const HostResult r = RunHost(s, p, io);
  ASSERT_TRUE(r.completed) << FaultName(r.fault);
  EXPECT_EQ(c.states_seen[static_cast<int>(HostState::kRunning)], 400);
  EXPECT_GT(c.states_seen[static_cast<int>(HostState::kParking)], 10);
  EXPECT_EQ(r.motion_rows.size(), 400u);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

// The MPC chain (config/washout/mpc.yaml) in the host loop: the roll task,
// live motion, and the planner's persistent-fallback fault with its safe
// park (one solver iteration: every tick with input falls back).
washout::ChainSpec MpcChain(bool capped) {
  mpc::RegisterMpcChainType();
  washout::ChainSpec c = config::LoadChainSpec(config::DefaultConfigDir() + "/washout/mpc.yaml");
  if (capped) {
    mpc::MpcSpec spec = static_cast<const mpc::MpcFactory&>(*c.stage).spec();
    spec.max_iter = 1;
    spec.eps_abs = 1e-14;
    spec.fault_ticks = 30;
    c.stage = std::make_shared<mpc::MpcFactory>(spec);
  }
  return c;
}

// Runs the host on the fast clock (no bus: nothing can reach a platform) for
// `ticks` run ticks with the counting hook, the simulated pilot of `s` (seed
// 5) unless io already has a motion source.
HostResult RunCounted(const RunSetup& s, HostIo io, int64_t ticks, Counter* c) {
  std::unique_ptr<pilot::SimulatedPilot> pilot;
  if (!io.motion) {
    pilot = MakePilot(s, "", 5, true);
    io.source = pilot.get();
  }
  HostParams p;
  p.run_ticks = ticks;
  p.fast_clock = true;
  io.inject = Count;
  io.inject_ctx = c;
  return RunHost(s, p, io);
}

TEST(TickAlloc, MpcChainRunAllocatesNothing) {
  RunSetup s = ResolveRun("", "one-to-one");
  s.motion.chain = MpcChain(false);
  Counter c;
  const HostResult r = RunCounted(s, HostIo{}, 500, &c);
  ASSERT_TRUE(r.completed) << FaultName(r.fault);
  EXPECT_EQ(c.states_seen[static_cast<int>(HostState::kRunning)], 500);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

TEST(TickAlloc, MpcLiveMotionAllocatesNothing) {
  RunSetup s = ResolveRun("", "one-to-one");
  const washout::ChainSpec chain = MpcChain(false);
  FakeMotion src;
  HostIo io;
  io.motion = &src;
  io.motion_chain = &chain;
  Counter c;
  const HostResult r = RunCounted(s, io, 400, &c);
  ASSERT_TRUE(r.completed) << FaultName(r.fault);
  EXPECT_EQ(r.motion_rows.size(), 400u);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

TEST(TickAlloc, MpcFallbackFaultAndSafeParkAllocateNothing) {
  RunSetup s = ResolveRun("", "one-to-one");
  s.motion.chain = MpcChain(true);
  Counter c;
  const HostResult r = RunCounted(s, HostIo{}, 500, &c);
  ASSERT_EQ(r.fault, FaultCode::kWashoutPlanner) << FaultName(r.fault);
  EXPECT_GT(c.states_seen[static_cast<int>(HostState::kFault)], 10);
  EXPECT_EQ(c.allocating_ticks, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking_ticks, 0) << "of " << c.ticks << " ticks";
}

}  // namespace
}  // namespace cybercue::host
