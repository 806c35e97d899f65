// The platform inside the tick: the run's pose and leg columns against the
// platform's own inverse kinematics and limits, and the Eq. (1) chain against
// the washout written out analytically.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/signal/lti_filter.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::task {
namespace {

constexpr double kLegTol = 1e-12;  // m, IK recomputed from the logged pose

config::TaskConfig Config() { return config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml"); }

class MotionInTask : public ::testing::TestWithParam<const char*> {};

TEST_P(MotionInTask, SetpointsAreIkOfPoseWithinLimitsAndPhiWIsEq1) {
  const auto cfg = Config();
  const auto cond = config::ResolveCondition(cfg, GetParam());
  const auto setup = config::LoadMotionSetup(cfg, "", "");
  RollTrackingTask task(cfg.task, cond, setup);
  pilot::SimulatedPilot pilot(config::LoadPilotFile(config::DefaultPilotFile(cfg, cond)), cfg.task.dt, 7, true);
  const auto rows = RunOffline(task, pilot, cfg.task.ticks());

  const auto& g = setup.platform.geometry;
  const platform::StewartPlatform sp(g);
  // The Eq. (1) washout, rebuilt independently of the chain code.
  signal::LtiFilter eq1(washout::RollWashoutTf(cond), cfg.task.dt);
  double max_leg_rate = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    platform::Pose q;
    for (int i = 0; i < 6; ++i) q[i] = r.pose[i];
    const platform::Legs l = sp.InverseKinematics(q);
    for (int i = 0; i < 6; ++i) {
      ASSERT_NEAR(r.legs[i], l[i], kLegTol) << "tick " << k;
      ASSERT_GE(r.legs[i], g.leg_min);
      ASSERT_LE(r.legs[i], g.leg_max);
      if (k > 0) max_leg_rate = std::max(max_leg_rate, std::abs(r.legs[i] - rows[k - 1].legs[i]) / cfg.task.dt);
    }
    // Roll-only task: no other DOF moves; the seed's small roll never limits.
    EXPECT_EQ(r.pose[0], 0.0);
    EXPECT_EQ(r.pose[1], 0.0);
    EXPECT_EQ(r.pose[2], 0.0);
    EXPECT_EQ(r.pose[4], 0.0);
    EXPECT_EQ(r.pose[5], 0.0);
    EXPECT_FALSE(r.limited);
    ASSERT_EQ(r.phi_w, r.pose[3]);
    ASSERT_EQ(r.phi_w, eq1.Step(r.phi)) << "tick " << k;
  }
  EXPECT_LE(max_leg_rate, g.leg_speed_max);
}

INSTANTIATE_TEST_SUITE_P(SeedConditions, MotionInTask,
                         ::testing::Values("no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"));

TEST(MotionInTask, ChainFileReplacesEq1) {
  // The shipped Eq. (1) chain file for k1-w0.5 run under a different condition
  // name gives the k1-w0.5 washout: the chain, not the name, decides.
  const auto cfg = Config();
  const auto setup = config::LoadMotionSetup(cfg, "", std::string(CYBERCUE_CONFIG_DIR) + "/washout/eq1-k1-w0.5.yaml");
  RollTrackingTask a(cfg.task, config::ResolveCondition(cfg, "one-to-one"), setup);
  RollTrackingTask b(cfg.task, config::ResolveCondition(cfg, "k1-w0.5"), config::DefaultMotionSetup());
  RecordedStick stick(std::vector<double>(9000, 0.001));
  const auto ra = RunOffline(a, stick, 9000);
  const auto rb = RunOffline(b, stick, 9000);
  for (size_t k = 0; k < ra.size(); ++k) ASSERT_EQ(ra[k].phi_w, rb[k].phi_w) << k;
}

}  // namespace
}  // namespace cybercue::task
