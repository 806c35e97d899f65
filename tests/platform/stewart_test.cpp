// Stewart kinematics: IK against an independent formulation, Jacobian against
// finite differences, IK <-> FK round trip, loud FK failure, and geometry
// validation errors naming file and key.
#include "common/cli.h"
#include "cybercue/platform/stewart.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <regex>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "cybercue/config/platform_file.h"
#include "cybercue/platform/platform_config.h"

namespace cybercue::platform {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kIkTol = 1e-12;   // m, two formulations of the same geometry
constexpr double kFdTol = 1e-6;    // central differences with h = 1e-6
constexpr double kPoseTol = 1e-8;  // m / rad, FK pose recovery

std::string Simona() { return std::string(CYBERCUE_CONFIG_DIR) + "/platform/simona.yaml"; }

class StewartTest : public ::testing::Test {
 protected:
  StewartTest() : cfg_(config::LoadPlatformConfig(Simona())), sp_(cfg_.geometry) {}
  Pose RandomPose(std::mt19937& rng, double scale = 1.0) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Pose q;
    q << 0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng), 15 * kDeg * u(rng), 15 * kDeg * u(rng), 15 * kDeg * u(rng);
    return scale * q;
  }
  PlatformConfig cfg_;
  StewartPlatform sp_;
};

TEST_F(StewartTest, NeutralLegsFromShippedReasoning) {
  // Every leg reaches 1.2874 m horizontally and h = 2.49 m vertically.
  const double l0 = std::hypot(1.28740, 2.49);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sp_.neutral_legs()[i], l0, 2e-5);
}

TEST_F(StewartTest, IkMatchesAngleAxisFormulation) {
  std::mt19937 rng(1);
  const auto& g = sp_.geometry();
  for (int n = 0; n < 1000; ++n) {
    const Pose q = RandomPose(rng);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(q[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(q[4], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Legs l = sp_.InverseKinematics(q);
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector3d top = Eigen::Vector3d(0, 0, -g.neutral_height) + q.head<3>() + R * g.platform_joints[i];
      EXPECT_NEAR(l[i], (top - g.base_joints[i]).norm(), kIkTol);
    }
  }
}

TEST_F(StewartTest, PureHeaveIsPythagoras) {
  Pose q = Pose::Zero();
  q[2] = 0.3;  // 0.3 m down
  const Legs l = sp_.InverseKinematics(q);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(l[i], std::hypot(1.28740, 2.49 - 0.3), 2e-5);
}

TEST_F(StewartTest, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  for (int n = 0; n < 200; ++n) {
    const Pose q = RandomPose(rng);
    const Jacobian J = sp_.JacobianAt(q);
    Legs l_ik;
    Jacobian J2;
    sp_.InverseKinematics(q, &l_ik, &J2);
    EXPECT_EQ(l_ik, sp_.InverseKinematics(q));
    EXPECT_EQ(J, J2);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Pose qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Legs fd = (sp_.InverseKinematics(qp) - sp_.InverseKinematics(qm)) / (2 * h);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(J(i, j), fd[i], kFdTol) << i << "," << j;
    }
  }
}

TEST_F(StewartTest, LegRatesAreTimeDerivativeOfIk) {
  // Along q(t) = a + b t: (l(t+h) - l(t-h)) / 2h = J(q) b.
  std::mt19937 rng(3);
  for (int n = 0; n < 100; ++n) {
    const Pose a = RandomPose(rng), b = RandomPose(rng);
    const double h = 1e-6;
    const Legs fd = (sp_.InverseKinematics(a + h * b) - sp_.InverseKinematics(a - h * b)) / (2 * h);
    EXPECT_LT((sp_.LegRates(a, b) - fd).cwiseAbs().maxCoeff(), kFdTol);
  }
}

TEST_F(StewartTest, FkRoundTripFromNearbyAndFromNeutral) {
  std::mt19937 rng(4);
  for (int n = 0; n < 1000; ++n) {
    const Pose q = RandomPose(rng);
    const Legs l = sp_.InverseKinematics(q);
    const Pose guess = q + RandomPose(rng, 0.05);
    for (const Pose& g : {guess, Pose::Zero().eval()}) {
      const FkResult r = sp_.ForwardKinematics(l, g);
      ASSERT_TRUE(r.ok()) << FkStatusName(r.status);
      EXPECT_LT(r.residual, StewartPlatform::kFkTolerance);
      EXPECT_LT((sp_.InverseKinematics(r.pose) - l).cwiseAbs().maxCoeff(), StewartPlatform::kFkTolerance);
      EXPECT_LT((r.pose - q).cwiseAbs().maxCoeff(), kPoseTol);
    }
  }
}

TEST_F(StewartTest, FkFailsLoudly) {
  Legs impossible = sp_.neutral_legs();
  impossible[0] = 0.2;  // one leg far shorter than any assembly allows
  FkResult r = sp_.ForwardKinematics(impossible, Pose::Zero());
  EXPECT_FALSE(r.ok());
  EXPECT_GE(r.residual, StewartPlatform::kFkTolerance);
  Legs far = Legs::Constant(50.0);
  EXPECT_FALSE(sp_.ForwardKinematics(far, Pose::Zero()).ok());
  Legs nan = sp_.neutral_legs();
  nan[3] = NAN;
  r = sp_.ForwardKinematics(nan, Pose::Zero());
  EXPECT_EQ(r.status, FkStatus::kBadInput);
}

TEST_F(StewartTest, ParkPoseIsLowestInRange) {
  const Pose park = sp_.park_pose();
  EXPECT_GT(park[2], 0.3);
  const Legs l = sp_.InverseKinematics(park);
  EXPECT_TRUE(sp_.InRange(l));
  EXPECT_NEAR(l.minCoeff(), sp_.geometry().leg_min, 1e-9);
  EXPECT_NEAR(sp_.LengthUsage(l), 1.0, 1e-8);
  EXPECT_EQ(sp_.LengthUsage(sp_.neutral_legs()), 0.0);
}

// ---- geometry errors ----

std::string SimonaText() {
  std::ifstream in(Simona());
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string ErrorFor(const std::string& text) {
  const testing::TempDir dir;  // removed with the file on return
  const std::string path = dir / "bad-platform.yaml";
  std::ofstream(path) << text;
  try {
    config::LoadPlatformConfig(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

void ExpectError(const std::string& err, const std::string& key, const std::string& what) {
  EXPECT_NE(err.find("bad-platform.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("key '" + key + "'"), std::string::npos) << err;
  EXPECT_NE(err.find(what), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << "one line: " << err;
}

TEST(GeometryErrorsTest, ShippedFileLoads) { EXPECT_EQ(ErrorFor(SimonaText()), ""); }

TEST(GeometryErrorsTest, JointsNotSix) {
  ExpectError(ErrorFor(Replace(SimonaText(), "  - [-0.749213, -1.854368, 0.0]   # 2.0 m at 248 deg\n", "")),
              "base_joints", "expected 6 rows");
}

TEST(GeometryErrorsTest, MinNotBelowMax) {
  ExpectError(ErrorFor(Replace(SimonaText(), "{min: 2.225, max: 3.375}", "{min: 3.4, max: 3.375}")), "leg_length",
              "min must be < max");
}

TEST(GeometryErrorsTest, NeutralOutsideLegRange) {
  ExpectError(ErrorFor(Replace(SimonaText(), "neutral_height: 2.49", "neutral_height: 3.6")), "neutral_height",
              "outside the leg range");
}

TEST(GeometryErrorsTest, DegenerateLayout) {
  // Upper joints on one line through the origin: a rotation about that line
  // moves no joint, so the Jacobian is singular.
  std::string t = SimonaText();
  const std::regex plat(R"(platform_joints:[^\n]*\n(  - \[[^\n]*\n){6})");
  t = std::regex_replace(t, plat,
                         "platform_joints:\n  - [1.0, 0, 0]\n  - [-1.0, 0, 0]\n  - [0.5, 0, 0]\n"
                         "  - [-0.5, 0, 0]\n  - [0.2, 0, 0]\n  - [-0.2, 0, 0]\n");
  ExpectError(ErrorFor(t), "platform_joints", "degenerate layout");
}

TEST(GeometryErrorsTest, CoincidentJointsAndCentroid) {
  ExpectError(ErrorFor(Replace(SimonaText(), "[ 1.980536,  0.278346, 0.0]", "[ 1.980536, -0.278346, 0.0]")),
              "base_joints", "");
  ExpectError(ErrorFor(Replace(SimonaText(), "[ 1.070609, -1.189032, 0.0]", "[ 1.170609, -1.189032, 0.0]")),
              "platform_joints", "centroid");
}

TEST(GeometryErrorsTest, UnknownKeyAndBadSpeed) {
  ExpectError(ErrorFor(SimonaText() + "leg_sped_max: 2\n"), "leg_sped_max", "unknown key");
  ExpectError(ErrorFor(Replace(SimonaText(), "leg_speed_max: 1.0", "leg_speed_max: 0")), "leg_speed_max", "outside");
  ExpectError(ErrorFor(Replace(SimonaText(), "knee: 0.8", "knee: 1.5")), "limiter.knee", "outside");
}

}  // namespace
}  // namespace cybercue::platform
