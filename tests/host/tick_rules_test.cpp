// The real-time rules, proven: after warm-up, 9000 ticks (90 s at 100 Hz, a
// whole seed run) of the task with its simulated pilot (SUNDIALS ARKODE
// integrating the aircraft), of the MotionSystem
// with the 6-DOF classical chain and the actuator model, and of the host loop
// allocate nothing and take no lock on the tick's thread. Allocations are
// counted through the replaced global operator new, locks by interposing
// pthread_mutex_lock / trylock and the rwlock locks (tests/common/rt_counters.h).
#include "common/rt_counters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/task/roll_tracking_task.h"

namespace cybercue::host {
namespace {

using rt_counters::t_allocs;
using rt_counters::t_locks;

constexpr int kWarmup = 100;  // ticks before counting
constexpr int kTicks = 9000;  // counted ticks

// The counters must see what they count on this thread (else no test here
// could fail): one new, one std::mutex lock, one allocation inside a vector.
TEST(TickRules, CountersSeeAllocationsAndLocks) {
  // Measured first, checked after: gtest's own reporting allocates and locks.
  const long long a0 = t_allocs, l0 = t_locks;
  int* volatile p = new int(3);  // volatile: the new/delete pair may not be elided
  delete p;
  const long long after_new = t_allocs;
  void* volatile q = std::malloc(24);  // a C library's allocation counts too
  std::free(q);
  const long long after_malloc = t_allocs;
  std::mutex m;
  { std::lock_guard<std::mutex> g(m); }
  const long long after_lock = t_locks;
  std::vector<double> v;
  v.push_back(1.0);
  const long long after_vector = t_allocs;
  if (!rt_counters::kCountsMallocAndLocks) {  // a sanitizer build: operator new only
    EXPECT_EQ(after_new, a0 + 1);
    EXPECT_EQ(after_vector, a0 + 2);
    return;
  }
  EXPECT_EQ(after_new, a0 + 1);
  EXPECT_EQ(after_malloc, a0 + 2);
  EXPECT_EQ(after_lock, l0 + 1);
  EXPECT_EQ(after_vector, a0 + 3);
}

TEST(TickRules, TaskWithSimulatedPilot) {
  RunSetup s = ResolveRun("", "k1-w0.5");
  s.cfg.task.duration = (kWarmup + kTicks + 1) * s.cfg.task.dt;
  auto pilot = MakePilot(s, "", 3, true);
  task::RollTrackingTask task(s.cfg.task, s.condition, s.motion);
  pilot->Reset();
  long long allocs = 0, locks = 0;
  double sum = 0.0;
  for (int k = 0; k < kWarmup + kTicks; ++k) {
    const long long a = t_allocs, l = t_locks;
    const double u = pilot->Next(task.observation());
    const task::RunRow row = task.Row(u);
    task.Step(u);
    sum += row.e;
    if (k >= kWarmup) {
      allocs += t_allocs - a;
      locks += t_locks - l;
    }
  }
  ASSERT_FALSE(task.failed());
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(locks, 0);
}

TEST(TickRules, MotionSystemClassicalChainWithActuatorModel) {
  auto platform = config::LoadPlatformConfig(config::DefaultPlatformFile());
  platform.motion_model.enabled = true;
  const auto chain = config::LoadChainSpec(config::DefaultConfigDir() + "/washout/classical.yaml");
  platform::MotionSystem ms(chain, platform, 0.01);
  ms.Reset(platform::Phase::kRunning);
  long long allocs = 0, locks = 0;
  double legs = 0.0;
  for (int k = 0; k < kWarmup + kTicks; ++k) {
    const double t = 0.01 * k;
    washout::AircraftMotion m;
    m.fx = 1.5 * std::sin(0.7 * t);
    m.fy = -1.0 * std::sin(1.3 * t);
    m.fz = 0.8 * std::sin(2.1 * t);
    m.p = 0.1 * std::sin(1.1 * t);
    m.q = 0.08 * std::cos(0.9 * t);
    m.r = 0.05 * std::sin(0.5 * t);
    m.phi = 0.1 * std::sin(0.3 * t);
    const long long a = t_allocs, l = t_locks;
    const auto& out = ms.Step(m);
    if (k >= kWarmup) {
      allocs += t_allocs - a;
      locks += t_locks - l;
    }
    legs += out.legs[0];
  }
  EXPECT_TRUE(std::isfinite(legs));
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(locks, 0);
}

// The host loop: counted between consecutive calls of the fault-injection
// hook, which runs inside every tick (engage, 9000 run ticks, park).
struct Between {
  long long last_allocs = -1, last_locks = -1;
  long long ticks = 0, allocs = 0, locks = 0, run_ticks = 0;
};

void CountTick(void* c, HostState state, int64_t, int64_t, task::RunRow&, InjectedFaults&) noexcept {
  auto* x = static_cast<Between*>(c);
  if (x->ticks >= kWarmup) {
    x->allocs += t_allocs - x->last_allocs;
    x->locks += t_locks - x->last_locks;
  }
  x->last_allocs = t_allocs;
  x->last_locks = t_locks;
  ++x->ticks;
  if (state == HostState::kRunning) ++x->run_ticks;
}

TEST(TickRules, HostLoopNineThousandRunTicks) {
  RunSetup s = ResolveRun("", "k1-w0.5");
  s.cfg.task.duration = kTicks * s.cfg.task.dt;
  auto pilot = MakePilot(s, "", 4, true);
  HostParams p;
  p.run_ticks = kTicks;
  p.fast_clock = true;  // no bus: nothing can reach a platform
  HostIo io;
  io.source = pilot.get();
  Between c;
  io.inject = CountTick;
  io.inject_ctx = &c;
  const HostResult r = RunHost(s, p, io);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(c.run_ticks, kTicks);
  EXPECT_EQ(c.allocs, 0) << "over " << c.ticks << " ticks";
  EXPECT_EQ(c.locks, 0) << "over " << c.ticks << " ticks";
}

}  // namespace
}  // namespace cybercue::host
