// The limiter: 1e5 random aggressive inputs produce zero out-of-range leg
// setpoints and zero over-speed steps; limiting is smooth and flagged.
#include "cybercue/platform/limiter.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/washout/chain.h"

namespace cybercue::platform {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;
constexpr int kTicks = 100000;

PlatformConfig Simona() { return config::LoadPlatformConfig(config::DefaultPlatformFile()); }

struct Violations {
  int length = 0, speed = 0, rigid = 0;
};

void Check(const StewartPlatform& sp, const Legs& legs, const Legs& prev, const Pose& pose, Violations* v) {
  const auto& g = sp.geometry();
  for (int i = 0; i < 6; ++i) {
    if (!(legs[i] >= g.leg_min && legs[i] <= g.leg_max)) ++v->length;
    if (!(std::abs(legs[i] - prev[i]) <= g.leg_speed_max * kDt)) ++v->speed;
  }
  if (!((sp.InverseKinematics(pose) - legs).cwiseAbs().maxCoeff() == 0.0)) ++v->rigid;
}

TEST(LimiterPropertyTest, RandomPosesNeverLeaveTheEnvelope) {
  const auto cfg = Simona();
  StewartPlatform sp(cfg.geometry);
  SetpointLimiter lim(sp, cfg.limiter, kDt);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> hold(1, 60);
  Violations v;
  int limited = 0;
  Pose req = Pose::Zero();
  int left = 0;
  Legs prev = lim.current().legs;
  for (int k = 0; k < kTicks; ++k) {
    if (left-- <= 0) {
      // Random poses far beyond the workspace, jumps, and the odd NaN/inf.
      req << 3 * u(rng), 3 * u(rng), 3 * u(rng), 90 * kDeg * u(rng), 90 * kDeg * u(rng), 180 * kDeg * u(rng);
      if (k % 997 == 0) req[k % 6] = NAN;
      if (k % 1499 == 0) req[(k + 1) % 6] = INFINITY;
      left = hold(rng);
    }
    const auto& s = lim.Step(req);
    Check(sp, s.legs, prev, s.pose, &v);
    if (s.limited) ++limited;
    if (!s.limited) EXPECT_EQ(s.pose, req);
    prev = s.legs;
  }
  EXPECT_EQ(v.length, 0);
  EXPECT_EQ(v.speed, 0);
  EXPECT_EQ(v.rigid, 0);
  EXPECT_GT(limited, kTicks / 2);  // the inputs really were aggressive
  RecordProperty("gate_holds", static_cast<int>(lim.gate_holds()));
}

TEST(LimiterPropertyTest, ViolentAircraftThroughClassicalWashout) {
  const auto cfg = Simona();
  MotionSystem ms(config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/classical.yaml"), cfg, kDt);
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> hold(1, 300);
  Violations v;
  int limited = 0;
  washout::AircraftMotion m;
  int left = 0;
  Legs prev = ms.output().legs;
  for (int k = 0; k < kTicks; ++k) {
    if (left-- <= 0) {
      // Full stick and violent turbulence: +-3 g specific force, +-2 rad/s rates.
      m.fx = 30 * u(rng);
      m.fy = 30 * u(rng);
      m.fz = 30 * u(rng);
      m.p = 2 * u(rng);
      m.q = 2 * u(rng);
      m.r = 2 * u(rng);
      m.phi = 1.5 * u(rng);
      left = hold(rng);
    }
    const auto& out = ms.Step(m);
    Check(ms.platform(), out.legs, prev, out.pose, &v);
    for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(out.leg_rates[i]), cfg.geometry.leg_speed_max * (1 + 1e-12));
    if (out.limited) ++limited;
    if (!out.limited) ASSERT_EQ(out.pose, out.washout_pose) << "an unflagged change at k=" << k;
    prev = out.legs;
  }
  EXPECT_EQ(v.length, 0);
  EXPECT_EQ(v.speed, 0);
  EXPECT_EQ(v.rigid, 0);
  EXPECT_GT(limited, 1000);
  EXPECT_EQ(ms.gate_holds(), 0);
}

TEST(LimiterTest, SoftKneeIsNotAHardClip) {
  // Ask for roll rising at 10 deg/s to 60 deg, far past the stroke. The legs
  // must slow into the limit: their second difference stays a small fraction
  // of the per-tick step (a hard clip would stop them within one tick).
  const auto cfg = Simona();
  StewartPlatform sp(cfg.geometry);
  SetpointLimiter lim(sp, cfg.limiter, kDt);
  Legs l_prev = lim.current().legs, d_prev = Legs::Zero();
  double max_step = 0.0, max_jerk = 0.0, prev_roll = 0.0;
  bool monotone = true;
  int limited = 0;
  for (int k = 1; k <= 600; ++k) {
    Pose req = Pose::Zero();
    req[3] = 10 * kDeg * k * kDt;
    const auto& s = lim.Step(req);
    const Legs d = s.legs - l_prev;
    max_step = std::max(max_step, d.cwiseAbs().maxCoeff());
    if (k > 1) max_jerk = std::max(max_jerk, (d - d_prev).cwiseAbs().maxCoeff());
    if (s.pose[3] < prev_roll) monotone = false;
    prev_roll = s.pose[3];
    limited += s.limited;
    l_prev = s.legs;
    d_prev = d;
  }
  EXPECT_TRUE(monotone);
  EXPECT_GT(limited, 100);
  EXPECT_LT(sp.LengthUsage(l_prev), 1.0);
  EXPECT_GT(sp.LengthUsage(l_prev), 0.95);
  EXPECT_LT(max_jerk, 0.1 * max_step) << "max step " << max_step << " m, max jerk " << max_jerk;
}

TEST(LimiterTest, SpeedIsLimitedSmoothlyAndFlagged) {
  const auto cfg = Simona();
  StewartPlatform sp(cfg.geometry);
  SetpointLimiter lim(sp, cfg.limiter, kDt);
  Pose req = Pose::Zero();
  req[0] = 0.3;  // a 0.3 m surge jump in one tick
  Legs prev = lim.current().legs;
  int ticks = 0;
  while (lim.current().pose != req && ticks < 1000) {
    const auto& s = lim.Step(req);
    EXPECT_LE((s.legs - prev).cwiseAbs().maxCoeff(), cfg.geometry.leg_speed_max * kDt);
    if (s.pose != req) EXPECT_TRUE(s.limited);
    prev = s.legs;
    ++ticks;
  }
  // The longest leg change over leg_speed_max * dt is a lower bound.
  const double travel = (sp.InverseKinematics(req) - sp.neutral_legs()).cwiseAbs().maxCoeff();
  EXPECT_GE(ticks, std::ceil(travel / (cfg.geometry.leg_speed_max * kDt)));
  EXPECT_GT(travel, 0.1);
  EXPECT_LT(ticks, 1000);
}

}  // namespace
}  // namespace cybercue::platform
