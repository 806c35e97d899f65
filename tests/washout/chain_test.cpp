// The washout chain: Eq. (1) as a one-block chain equals the spine's washout
// bit for bit, matches the independent reference run, and the YAML loader and
// the classical configuration behave as specified.
#include "cybercue/washout/chain.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/csv.h"
#include "cybercue/task/roll_tracking_task.h"

namespace cybercue::washout {
void PrintTo(const Condition& c, std::ostream* os) { *os << c.name; }
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class Eq1ChainTest : public ::testing::TestWithParam<Condition> {};

TEST_P(Eq1ChainTest, EqualsSpineWashoutBitForBit) {
  const Condition c = GetParam();
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  task::RollTrackingTask task(cfg.task, c, config::DefaultMotionSetup());
  WashoutChain chain(Eq1ChainSpec(c), cfg.task.dt);
  int mismatches = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto& obs = task.observation();
    AircraftMotion m;
    m.phi = obs.phi;
    const Pose pose = chain.Step(m);
    if (!SameBits(pose[kRoll], obs.phi_w)) ++mismatches;
    for (int i : {kX, kY, kZ, kPitch, kYaw}) EXPECT_EQ(pose[i], 0.0);
    // A made-up, lively stick (rad of roll-equivalent).
    const double t = k * cfg.task.dt;
    task.Step(0.05 * std::sin(1.3 * t) + 0.03 * std::sin(4.1 * t + 0.5));
  }
  EXPECT_EQ(mismatches, 0) << "condition " << c.name;
}

INSTANTIATE_TEST_SUITE_P(SeedConditions, Eq1ChainTest, ::testing::ValuesIn(SeedConditions()), [](const auto& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

TEST(Eq1ChainTest, MatchesExactlyIntegratedReferenceRun) {
  // phi_w in the reference was integrated exactly from continuous phi; FOH on
  // 100 Hz samples of phi is accurate to ~1e-5 deg.
  constexpr double kTolDeg = 1e-4;
  const auto table = io::ReadCsv(std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv");
  const auto& phi = table.Column("phi");
  const auto& phi_w = table.Column("phi_w");
  WashoutChain chain(Eq1ChainSpec({"k1-w0.5", 1.0, 0.5}), kDt);
  double worst = 0.0;
  for (size_t k = 0; k < table.rows(); ++k) {
    AircraftMotion m;
    m.phi = phi[k] * kDeg;
    worst = std::max(worst, std::abs(chain.Step(m)[kRoll] / kDeg - phi_w[k]));
  }
  EXPECT_LT(worst, kTolDeg);
  EXPECT_EQ(table.rows(), 9000u);
}

TEST(ChainYamlTest, ShippedEq1FileEqualsFactory) {
  const auto spec = config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/eq1-k1-w0.5.yaml");
  WashoutChain a(spec, kDt), b(Eq1ChainSpec({"k1-w0.5", 1.0, 0.5}), kDt);
  for (int k = 0; k < 500; ++k) {
    AircraftMotion m;
    m.phi = std::sin(0.02 * k);
    EXPECT_TRUE(SameBits(a.Step(m)[kRoll], b.Step(m)[kRoll]));
  }
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  static const testing::TempDir dir;  // removed with its files when the test program exits
  const std::string path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& text) {
  const std::string path = WriteTemp("chain.yaml", text);
  try {
    config::LoadChainSpec(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ChainYamlTest, ErrorsNameFileLineAndKey) {
  const std::string e1 = LoadError(
      "channels:\n  - name: r\n    input: phi\n    output: roll\n    blocks:\n"
      "      - {type: high_pass, omega: 0.5, omgea_b: 1}\n");
  EXPECT_NE(e1.find("chain.yaml:6"), std::string::npos) << e1;
  EXPECT_NE(e1.find("omgea_b"), std::string::npos) << e1;
  EXPECT_NE(e1.find("unknown key"), std::string::npos) << e1;
  const std::string e2 =
      LoadError("channels:\n  - name: r\n    input: rho\n    output: roll\n    blocks: [{type: gain, k: 1}]\n");
  EXPECT_NE(e2.find("channels[0].input"), std::string::npos) << e2;
  const std::string e3 =
      LoadError("channels:\n  - name: r\n    input: p\n    output: roll\n    blocks: [{type: wobble}]\n");
  EXPECT_NE(e3.find("unknown block type"), std::string::npos) << e3;
  const std::string e4 = LoadError(
      "channels:\n  - name: r\n    input: p\n    output: roll\n"
      "    blocks: [{type: high_pass, order: 2, omega: -1}]\n");
  EXPECT_NE(e4.find("omega"), std::string::npos) << e4;
  // omega_b is not a parameter of an order-2 high-pass: unknown, not ignored.
  const std::string e5 = LoadError(
      "channels:\n  - name: r\n    input: p\n    output: roll\n"
      "    blocks: [{type: high_pass, order: 2, omega: 1, omega_b: 1}]\n");
  EXPECT_NE(e5.find("omega_b"), std::string::npos) << e5;
  EXPECT_EQ(LoadError("channels: []\n").empty(), false);
}

class ClassicalTest : public ::testing::Test {
 protected:
  ClassicalTest() : chain_(config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/classical.yaml"), kDt) {}
  WashoutChain chain_;
};

TEST_F(ClassicalTest, SustainedSwayIsWashedOutAndCuedByTilt) {
  // A sustained sideways specific force: the sway position washes out back to
  // 0, and the roll tilt settles at -K fy / g (small angle), reached no faster
  // than 3 deg/s.
  constexpr double kFy = 1.0;  // m/s^2
  Pose pose, prev = Pose::Zero();
  double max_tilt_rate = 0.0;
  for (int k = 0; k < 6000; ++k) {
    AircraftMotion m;
    m.fy = kFy;
    pose = chain_.Step(m);
    max_tilt_rate = std::max(max_tilt_rate, std::abs(pose[kRoll] - prev[kRoll]) / kDt);
    prev = pose;
  }
  EXPECT_NEAR(pose[kY], 0.0, 1e-7);  // analytic: 0.043 e^{-0.25 t} -> 1e-8 at 60 s
  EXPECT_NEAR(pose[kRoll], -0.6 * kFy / kGravity, 1e-6);
  EXPECT_LE(max_tilt_rate, 0.05235988 * (1 + 1e-9));  // the file's 3 deg/s, rad/s
  EXPECT_EQ(pose[kX], 0.0);
  EXPECT_EQ(pose[kPitch], 0.0);
}

TEST_F(ClassicalTest, RollRateIsHighPassedAndIntegrated) {
  // Constant p: attitude of K p / w_hp (1 - e^{-w t}) -> 0.6 * 0.1 / 1.0. The
  // fused gain-high-pass-integrator is exact for a held step.
  Pose pose;
  for (int k = 0; k < 3000; ++k) {
    AircraftMotion m;
    m.p = 0.1;
    pose = chain_.Step(m);
    const double t = k * kDt;
    ASSERT_NEAR(pose[kRoll], 0.06 * (1 - std::exp(-t)), 1e-12) << "k=" << k;
  }
}

TEST_F(ClassicalTest, LinearRunsAreFused) {
  // surge: gain+hp+int+int -> 1 filter; tilt: gain+lp+gain -> 1, then rate limit.
  const auto n = chain_.StagesPerChannel();
  ASSERT_EQ(n.size(), 8u);
  EXPECT_EQ(n[0], 1u);
  EXPECT_EQ(n[3], 1u);
  EXPECT_EQ(n[6], 2u);
}

TEST_F(ClassicalTest, SurgeStepReturnsToNeutral) {
  double peak = 0.0;
  Pose pose;
  for (int k = 0; k < 8000; ++k) {
    AircraftMotion m;
    m.fx = 2.0;
    pose = chain_.Step(m);
    peak = std::max(peak, std::abs(pose[kX]));
  }
  EXPECT_GT(peak, 0.05);
  EXPECT_NEAR(pose[kX], 0.0, 1e-6);
}

}  // namespace
}  // namespace cybercue::washout
