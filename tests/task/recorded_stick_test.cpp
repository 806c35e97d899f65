// task::RecordedStick, the one recorded-input source of replay, host --stick
// FILE and Python: sample k at tick k, a centred stick (0) outside the record.
#include "cybercue/task/recorded_stick.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::aircraft {
// gtest prints the integrator's name (not its bytes); the anonymous namespaces
// below are not searched for an aircraft:: type's PrintTo.
static void PrintTo(IntegratorKind k, std::ostream* os) { *os << ToString(k); }
}  // namespace cybercue::aircraft

namespace cybercue::task {
namespace {

Observation At(int64_t k) {
  Observation o;
  o.k = k;
  return o;
}

TEST(RecordedStick, PlaysSampleKAtTickK) {
  const std::vector<double> u = {0.1, -0.2, 0.3, 1e-300, -0.0};
  RecordedStick s(u);
  ASSERT_EQ(s.size(), u.size());
  for (int64_t k = 0; k < static_cast<int64_t>(u.size()); ++k) EXPECT_EQ(s.Next(At(k)), u[k]);
}

TEST(RecordedStick, IsCentredOutsideTheRecord) {
  RecordedStick s({0.5, 0.6});
  EXPECT_EQ(s.Next(At(-1)), 0.0);
  EXPECT_EQ(s.Next(At(2)), 0.0);  // past the end: released, not held at 0.6
  EXPECT_EQ(s.Next(At(1000000)), 0.0);
  RecordedStick empty({});
  EXPECT_EQ(empty.Next(At(0)), 0.0);
}

// Replaying the u a closed-loop run logged reproduces that run bit for bit
// (the property host == replay rests on): the pilot that flew it saw the
// observations, the recording does not, and they agree anyway.
TEST(RecordedStick, ReplayOfAPilotsRunIsBitIdentical) {
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  const auto cond = config::ResolveCondition(cfg, cfg.conditions.back().name);
  RollTrackingTask task(cfg.task, cond, config::DefaultMotionSetup());
  pilot::SimulatedPilot pilot(config::LoadPilotFile(config::DefaultPilotFile(cfg, cond)), cfg.task.dt, 7,
                              /*remnant_on=*/true);
  const auto a = RunOffline(task, pilot, 2000);
  std::vector<double> logged;
  for (const auto& r : a) logged.push_back(r.u);
  RecordedStick second(logged);
  RollTrackingTask fresh(cfg.task, cond, config::DefaultMotionSetup());
  const auto b = RunOffline(fresh, second, 2000);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].phi, b[k].phi) << k;
    ASSERT_EQ(a[k].phi_w, b[k].phi_w) << k;
    ASSERT_EQ(a[k].e, b[k].e) << k;
  }
}

}  // namespace
}  // namespace cybercue::task

namespace cybercue::task {
namespace {

// Reset() restores the state a new task starts in, bit for bit, for each
// integrator: a second run on the same task equals the first.
class TaskResetTest : public ::testing::TestWithParam<aircraft::IntegratorKind> {};

TEST_P(TaskResetTest, SecondRunOnTheSameTaskEqualsTheFirst) {
  auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  cfg.task.integrator.kind = GetParam();
  const auto cond = config::ResolveCondition(cfg, cfg.conditions.back().name);
  RollTrackingTask task(cfg.task, cond, config::DefaultMotionSetup());
  std::vector<double> u(1500);
  for (size_t k = 0; k < u.size(); ++k)
    u[k] = 0.02 * std::sin(0.011 * static_cast<double>(k) * static_cast<double>(k % 7));
  RecordedStick s1(u), s2(u);
  const auto a = RunOffline(task, s1, 1500);
  const auto b = RunOffline(task, s2, 1500);
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].phi, b[k].phi) << k;
    ASSERT_EQ(a[k].phi_w, b[k].phi_w) << k;
    ASSERT_EQ(a[k].legs[0], b[k].legs[0]) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, TaskResetTest,
                         ::testing::Values(aircraft::IntegratorKind::kExact, aircraft::IntegratorKind::kArkode,
                                           aircraft::IntegratorKind::kCvode),
                         [](const auto& info) { return aircraft::ToString(info.param); });

}  // namespace
}  // namespace cybercue::task
