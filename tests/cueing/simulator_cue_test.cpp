// The simulator pilot's cue (cueing/simulator_cue.h) against closed forms:
// static tilts give g sin(theta), a surge sine gives its analytic
// acceleration, a coordinated tilt cancels, Euler rates map to body rates,
// and the lever arm of the reference point adds beta'' x r.
#include "cybercue/cueing/simulator_cue.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace cybercue::cueing {
namespace {

using washout::kGravity;
using washout::Pose;
constexpr double kDt = 0.01;
constexpr double kExact = 1e-9;  // m/s^2, rad/s: rounding of the second difference (1e-4 / dt^2 scale)
const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();

Pose MakePose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose p;
  p << x, y, z, roll, pitch, yaw;
  return p;
}

class StaticTiltTest : public ::testing::TestWithParam<double> {};

TEST_P(StaticTiltTest, PitchGivesGSinTheta) {
  const double th = GetParam();
  SimulatorCue cue(Eigen::Vector3d(0.3, -0.2, -1.0), kDt);  // the point does not matter at rest
  SimCue c;
  int n = 0;
  for (int k = 0; k < 5; ++k)
    if (cue.Step(MakePose(0.1, 0.0, -0.05, 0.0, th, 0.2), &c)) {
      ++n;
      EXPECT_NEAR(c.fx, kGravity * std::sin(th), kExact);
      EXPECT_NEAR(c.fy, 0.0, kExact);
      EXPECT_NEAR(c.fz, kGravity * (1 - std::cos(th)), kExact);
      EXPECT_NEAR(c.p, 0.0, kExact);
      EXPECT_NEAR(c.q, 0.0, kExact);
      EXPECT_NEAR(c.r, 0.0, kExact);
    }
  EXPECT_EQ(n, 3);  // one tick of latency after the first two poses
}

TEST_P(StaticTiltTest, RollGivesMinusGSinPhi) {
  const double phi = GetParam();
  const auto c = CueFromPoses(MakePose(0, 0, 0, phi, 0, 0), MakePose(0, 0, 0, phi, 0, 0), MakePose(0, 0, 0, phi, 0, 0),
                              kOrigin, kDt);
  EXPECT_NEAR(c.fy, -kGravity * std::sin(phi), kExact);
  EXPECT_NEAR(c.fx, 0.0, kExact);
}

INSTANTIATE_TEST_SUITE_P(Angles, StaticTiltTest, ::testing::Values(-0.4, -0.1, 0.0, 0.05, 0.3), [](const auto& info) {
  return "mrad" + std::to_string(static_cast<int>(std::lround(info.param * 1000 + 1000)));
});

class SurgeSineTest : public ::testing::TestWithParam<double> {};

TEST_P(SurgeSineTest, GivesTheAnalyticAcceleration) {
  const double w = GetParam();
  constexpr double kX = 0.2;  // m
  std::vector<Pose> poses;
  for (int k = 0; k < 2000; ++k) poses.push_back(MakePose(kX * std::sin(w * k * kDt), 0, 0, 0, 0, 0));
  const auto cues = CueTrajectory(poses, Eigen::Vector3d(0, 0, -1), kDt);
  // Central difference of a sine: exactly -X (2 sin(w dt/2)/dt)^2 sin(w t);
  // the continuous -X w^2 sin(w t) within its (w dt)^2/12 gain error.
  const double disc = std::pow(2 * std::sin(w * kDt / 2) / kDt, 2);
  const double rel = (w * kDt) * (w * kDt) / 12 * 1.01;
  for (size_t k = 1; k + 1 < poses.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    ASSERT_NEAR(cues[k].fx, -kX * disc * std::sin(w * t), kExact) << k;
    ASSERT_NEAR(cues[k].fx, -kX * w * w * std::sin(w * t), rel * kX * w * w + kExact) << k;
    ASSERT_NEAR(cues[k].fy, 0.0, kExact);
    ASSERT_NEAR(cues[k].fz, 0.0, kExact);
    ASSERT_NEAR(cues[k].q, 0.0, kExact);
  }
}

INSTANTIATE_TEST_SUITE_P(Frequencies, SurgeSineTest, ::testing::Values(0.1, 1.0, 5.0, 15.85),
                         [](const auto& info) { return "w" + std::to_string(static_cast<int>(info.param * 100)); });

TEST(CoordinatedTiltTest, RollWithLateralAccelerationGTanPhiCancels) {
  // A coordinated turn: rolled by phi and accelerating sideways at g tan(phi):
  // no side force, and the pilot is pressed into the seat with g / cos(phi).
  for (double phi : {0.1, 0.3, -0.5}) {
    const double ay = kGravity * std::tan(phi);
    std::vector<Pose> poses;
    for (int k = 0; k < 50; ++k) {
      const double t = k * kDt;
      poses.push_back(MakePose(0, 0.5 * ay * t * t, 0, phi, 0, 0));
    }
    const auto cues = CueTrajectory(poses, kOrigin, kDt);
    for (size_t k = 1; k + 1 < poses.size(); ++k) {
      EXPECT_NEAR(cues[k].fy, 0.0, 1e-7) << phi;  // t^2 up to 0.25 s^2: rounding of ~1e-3 m / 1e-4
      EXPECT_NEAR(cues[k].fz, kGravity - kGravity / std::cos(phi), 1e-7) << phi;
    }
  }
}

TEST(CoordinatedTiltTest, PitchWithSurgeAccelerationCancels) {
  const double th = 0.2, ax = -kGravity * std::tan(th);
  std::vector<Pose> poses;
  for (int k = 0; k < 50; ++k) poses.push_back(MakePose(0.5 * ax * k * k * kDt * kDt, 0, 0, 0, th, 0));
  const auto cues = CueTrajectory(poses, kOrigin, kDt);
  for (size_t k = 1; k + 1 < poses.size(); ++k) EXPECT_NEAR(cues[k].fx, 0.0, 1e-7);
}

TEST(BodyRateTest, EulerRatesMapToBodyRates) {
  // Constant yaw rate at a fixed pitch and roll (psi linear in t: the central
  // difference is exact): p = -sin(theta) r0, q = sin(phi) cos(theta) r0,
  // r = cos(phi) cos(theta) r0.
  const double phi = 0.2, th = 0.3, r0 = 0.4;
  const auto c = CueFromPoses(MakePose(0, 0, 0, phi, th, -r0 * kDt), MakePose(0, 0, 0, phi, th, 0),
                              MakePose(0, 0, 0, phi, th, r0 * kDt), kOrigin, kDt);
  EXPECT_NEAR(c.p, -std::sin(th) * r0, 1e-12);
  EXPECT_NEAR(c.q, std::sin(phi) * std::cos(th) * r0, 1e-12);
  EXPECT_NEAR(c.r, std::cos(phi) * std::cos(th) * r0, 1e-12);
}

TEST(LeverArmTest, RollAccelerationMovesTheHeadSideways) {
  // A head 1 m above the platform origin, small roll sine: f_y = phi'' * 1 m - g phi
  // (linearised; second-order terms bounded by the tolerance).
  constexpr double kPhi = 1e-3, kW = 2.0;
  std::vector<Pose> poses;
  for (int k = 0; k < 400; ++k) poses.push_back(MakePose(0, 0, 0, kPhi * std::sin(kW * k * kDt), 0, 0));
  const auto cues = CueTrajectory(poses, Eigen::Vector3d(0, 0, -1), kDt);
  constexpr double kTol = 1e-5;  // m/s^2: O(phi^2) terms and the difference error
  for (size_t k = 1; k + 1 < poses.size(); ++k) {
    const double t = static_cast<double>(k) * kDt, phi = kPhi * std::sin(kW * t);
    EXPECT_NEAR(cues[k].fy, -kW * kW * phi - kGravity * phi, kTol) << k;
  }
}

TEST(SimulatorCueTest, StreamingEqualsTrajectoryWithOneTickLatency) {
  std::vector<Pose> poses;
  for (int k = 0; k < 100; ++k) {
    const double t = k * kDt;
    poses.push_back(
        MakePose(0.1 * std::sin(t), 0.05 * std::cos(2 * t), 0.02 * t, 0.1 * std::sin(3 * t), 0.05, 0.2 * t));
  }
  const Eigen::Vector3d r(0.5, 0.1, -1.1);
  const auto traj = CueTrajectory(poses, r, kDt);
  SimulatorCue cue(r, kDt);
  for (size_t k = 0; k < poses.size(); ++k) {
    SimCue c;
    if (cue.Step(poses[k], &c))
      for (int i = 0; i < 6; ++i) EXPECT_EQ(c[i], traj[k - 1][i]) << k;
  }
}

}  // namespace
}  // namespace cybercue::cueing
