// MotionSystem: the Eq. (1) facade equals the spine, engage/park ramps are
// smooth and slow, and the motion-system model matches an independent
// integration of its ODE.
#include "cybercue/platform/motion_system.h"

#include <cmath>
#include <cstring>
#include <numbers>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/task/roll_tracking_task.h"

namespace cybercue::washout {
void PrintTo(const Condition& c, std::ostream* os) { *os << c.name; }
}  // namespace cybercue::washout

namespace cybercue::platform {
namespace {

constexpr double kDt = 0.01;
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class MotionSystemEq1Test : public ::testing::TestWithParam<washout::Condition> {};

TEST_P(MotionSystemEq1Test, PhiWEqualsSpineAndLegsFollowIk) {
  const auto c = GetParam();
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  task::RollTrackingTask task(cfg.task, c, config::DefaultMotionSetup());
  MotionSystem ms =
      MotionSystem::ForCondition(c, config::LoadPlatformConfig(config::DefaultPlatformFile()), cfg.task.dt);
  int mismatches = 0, limited = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto& obs = task.observation();
    washout::AircraftMotion m;
    m.phi = obs.phi;
    m.p = task.aircraft().roll_rate();
    m.p_dot = task.aircraft().roll_accel();
    const auto& out = ms.Step(m);
    mismatches += !SameBits(out.phi_w, obs.phi_w);
    limited += out.limited;
    EXPECT_EQ(out.k, k);
    EXPECT_EQ(out.legs, ms.platform().InverseKinematics(out.pose));
    const double t = k * cfg.task.dt;
    task.Step(0.05 * std::sin(1.3 * t) + 0.03 * std::sin(4.1 * t + 0.5));
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(limited, 0);
}

INSTANTIATE_TEST_SUITE_P(SeedConditions, MotionSystemEq1Test, ::testing::ValuesIn(washout::SeedConditions()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(MotionSystemTest, EngageAndParkAreSlowSmoothRamps) {
  const auto cfg = config::LoadPlatformConfig(config::DefaultPlatformFile());
  MotionSystem ms = MotionSystem::ForCondition({"k1-w0.5", 1.0, 0.5}, cfg, kDt);
  ms.Reset(Phase::kParked);
  EXPECT_FALSE(ms.Park());
  const washout::AircraftMotion still;
  auto run_until = [&](Phase target, double* max_speed, double* first_speed) {
    int n = 0;
    *max_speed = 0.0;
    *first_speed = -1.0;
    while (ms.phase() != target && n < 100000) {
      const auto& out = ms.Step(still);
      const double v = out.leg_rates.cwiseAbs().maxCoeff();
      if (*first_speed < 0) *first_speed = v;
      *max_speed = std::max(*max_speed, v);
      EXPECT_TRUE(ms.platform().InRange(out.legs));
      EXPECT_FALSE(out.limited);
      ++n;
    }
    return n;
  };
  ms.Step(still);
  EXPECT_EQ(ms.output().pose, ms.platform().park_pose());
  ASSERT_TRUE(ms.Engage());
  EXPECT_FALSE(ms.Engage());
  double vmax, v0;
  const int engage_ticks = run_until(Phase::kRunning, &vmax, &v0);
  EXPECT_LE(vmax, cfg.ramp.leg_speed);
  EXPECT_GT(vmax, 0.5 * cfg.ramp.leg_speed);  // not needlessly slow
  EXPECT_LT(v0, 0.01 * cfg.ramp.leg_speed);   // minimum jerk: starts from rest
  EXPECT_GE(engage_ticks * kDt, cfg.ramp.min_duration_s);
  EXPECT_EQ(ms.output().pose, Pose::Zero());
  // Running: a rolled pose, then park from there.
  washout::AircraftMotion rolled;
  rolled.phi = 5.0 * std::numbers::pi / 180.0;
  for (int k = 0; k < 100; ++k) ms.Step(rolled);
  EXPECT_GT(ms.output().pose[3], 0.01);
  ASSERT_TRUE(ms.Park());
  run_until(Phase::kParked, &vmax, &v0);
  EXPECT_LE(vmax, cfg.ramp.leg_speed);
  EXPECT_EQ(ms.output().pose, ms.platform().park_pose());
  EXPECT_EQ(ms.gate_holds(), 0);
}

class ActuatorModelTest : public ::testing::TestWithParam<double> {};

TEST_P(ActuatorModelTest, MatchesIndependentRk4OfTheOde) {
  // l'' = w^2 (l_cmd(t - tau) - l) - 2 zeta w l', with l_cmd linear between
  // samples. Reference: RK4 with 1000 substeps per tick.
  constexpr double kTol = 1e-9;  // m
  MotionModelParams p{true, 3.0, 0.6, GetParam()};
  ActuatorModel model(p, kDt);
  model.Reset(Legs::Constant(2.8));
  auto cmd = [](int k) { return k < 0 ? 2.8 : 2.8 + 0.1 * std::sin(0.7 * k * kDt) + (k >= 20 ? 0.05 : 0.0); };
  auto cmd_t = [&](double t) {  // linear interpolation of the samples
    const double kk = std::floor(t / kDt);
    const double f = t / kDt - kk;
    return (1 - f) * cmd(static_cast<int>(kk)) + f * cmd(static_cast<int>(kk) + 1);
  };
  const double w = 2 * std::numbers::pi * p.bandwidth_hz;
  auto rhs = [&](double t, double l, double v, double* dl, double* dv) {
    *dl = v;
    *dv = w * w * (cmd_t(t - p.delay_s) - l) - 2 * p.damping * w * v;
  };
  double l = 2.8, v = 0.0;
  const int sub = 1000;
  const double h = kDt / sub;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    if (k > 0) {
      for (int s = 0; s < sub; ++s) {
        const double t = (k - 1) * kDt + s * h;
        double k1l, k1v, k2l, k2v, k3l, k3v, k4l, k4v;
        rhs(t, l, v, &k1l, &k1v);
        rhs(t + h / 2, l + h / 2 * k1l, v + h / 2 * k1v, &k2l, &k2v);
        rhs(t + h / 2, l + h / 2 * k2l, v + h / 2 * k2v, &k3l, &k3v);
        rhs(t + h, l + h * k3l, v + h * k3v, &k4l, &k4v);
        l += h / 6 * (k1l + 2 * k2l + 2 * k3l + k4l);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
    }
    const Legs& out = model.Step(Legs::Constant(cmd(k)));
    worst = std::max(worst, std::abs(out[0] - l));
  }
  EXPECT_LT(worst, kTol);
}

// Delays of 0, 3 and 3.5 ticks, and a fraction of a tick.
INSTANTIATE_TEST_SUITE_P(Delays, ActuatorModelTest, ::testing::Values(0.0, 0.03, 0.035, 0.0025));

TEST(MotionSystemTest, ModelOnReportsModelledPlatformRoll) {
  auto cfg = config::LoadPlatformConfig(config::DefaultPlatformFile());
  cfg.motion_model.enabled = true;
  MotionSystem ms = MotionSystem::ForCondition({"one-to-one", 1.0, 0.0}, cfg, kDt);
  washout::AircraftMotion m;
  m.phi = 3.0 * std::numbers::pi / 180.0;  // a held roll step
  const auto& first = ms.Step(m);
  EXPECT_LT(std::abs(first.phi_w), 1e-6);  // the delay: nothing moved yet
  for (int k = 0; k < 300; ++k) {
    const auto& out = ms.Step(m);
    EXPECT_FALSE(out.model_fault);
    EXPECT_EQ(out.phi_w, out.model_pose[3]);
    EXPECT_LT((ms.platform().InverseKinematics(out.model_pose) - out.model_legs).cwiseAbs().maxCoeff(),
              StewartPlatform::kFkTolerance);
  }
  // Settled: the modelled platform reaches the commanded roll.
  EXPECT_NEAR(ms.output().phi_w, ms.output().pose[3], 1e-8);
  EXPECT_NEAR(ms.output().pose[3], m.phi, 1e-15);
}

// washout_nonlinear_active() says, tick by tick, what a standalone chain of
// the same spec fed the same motion says; a surge that grows past the tilt
// rate limit makes it true, a small one leaves it false.
TEST(MotionSystemTest, WashoutLimitActivityMatchesAStandaloneChain) {
  const auto chain = config::LoadChainSpec(config::DefaultConfigDir() + "/washout/classical.yaml");
  MotionSystem ms(chain, config::LoadPlatformConfig(config::DefaultPlatformFile()), kDt);
  washout::WashoutChain ref(chain, kDt);
  int active = 0, quiet_active = 0;
  for (int k = 0; k < 2000; ++k) {
    washout::AircraftMotion m;
    const double t = k * kDt;
    m.fx = k < 1000 ? 0.05 * std::sin(1.0 * t) : 3.0;  // then a sustained 3 m/s^2 surge
    (void)ms.Step(m);
    (void)ref.Step(m);
    ASSERT_EQ(ms.washout_nonlinear_active(), ref.nonlinear_active()) << k;
    if (ms.washout_nonlinear_active()) (k < 1000 ? quiet_active : active)++;
  }
  EXPECT_EQ(quiet_active, 0);
  EXPECT_GT(active, 10);
}

TEST(MotionSystemTest, BadConfigThrowsNamingKey) {
  auto cfg = config::LoadPlatformConfig(config::DefaultPlatformFile());
  cfg.ramp.leg_speed = 5.0;
  try {
    MotionSystem ms = MotionSystem::ForCondition({"k1-w0.5", 1.0, 0.5}, cfg, kDt);
    FAIL() << "accepted a ramp faster than the legs";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("engage.leg_speed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cybercue::platform
