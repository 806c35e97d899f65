// The MPC chain under `omct` and `tune`. A planner has no transfer function:
// omct's points are describing functions at the test's amplitude. While no
// constraint binds, the MPC (held reference) is the linear law of its
// unconstrained QP, so the describing function does not depend on the
// amplitude (homogeneity, checked at two amplitudes); where constraints bind
// the point is `limited` and the gain per unit input falls. tune, whose
// objectives are linear responses, refuses a planner chain.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/cueing/tune.h"
#include "cybercue/error.h"
#include "cybercue/mpc/mpc.h"

namespace cybercue::mpc {
namespace {

const std::string kConfig = CYBERCUE_CONFIG_DIR;

struct Fixture {
  washout::ChainSpec chain;
  platform::PlatformConfig platform;
};

const Fixture& Shipped() {
  static const Fixture f = [] {
    RegisterMpcChainType();
    Fixture x;
    x.chain = config::LoadChainSpec(kConfig + "/washout/mpc.yaml");
    x.platform = config::LoadPlatformConfig(kConfig + "/platform/simona.yaml");
    return x;
  }();
  return f;
}

// A sine of one input at two amplitudes (the second twice the first), with
// the output whose describing function is compared.
struct SineCase {
  const char* name;
  cueing::Channel input;
  int output;  // SimOutputName index
  double amplitude;
  double omega;  // rad/s
};

void PrintTo(const SineCase& c, std::ostream* os) { *os << c.name; }

class MpcDescribingFunction : public testing::TestWithParam<SineCase> {};

cueing::SineRun Sine(const SineCase& c, double amplitude) {
  const Fixture& f = Shipped();
  return cueing::RunSine(f.chain, f.platform, /*actuator=*/false, c.input, amplitude, c.omega, /*settle_s=*/6.0,
                         /*window_s=*/6.0);
}

TEST_P(MpcDescribingFunction, AmplitudeFreeWhileNoConstraintBinds) {
  // The QP is solved to eps_abs 1e-5 (absolute): at these amplitudes that is
  // far below 1 % of the response.
  constexpr double kTol = 0.01;  // relative difference of the complex responses
  const SineCase& c = GetParam();
  const auto a = Sine(c, c.amplitude), b = Sine(c, 2.0 * c.amplitude);
  ASSERT_FALSE(a.limited) << "constraints bound at the small amplitude: choose a smaller one";
  ASSERT_FALSE(b.limited);
  const auto ha = a.response[static_cast<size_t>(c.output)], hb = b.response[static_cast<size_t>(c.output)];
  ASSERT_GT(std::abs(ha), 0.05) << "the MPC does not cue this input at all";
  EXPECT_LT(std::abs(hb - ha) / std::abs(ha), kTol) << "|H| " << std::abs(ha) << " vs " << std::abs(hb);
}

INSTANTIATE_TEST_SUITE_P(Shipped, MpcDescribingFunction,
                         testing::Values(SineCase{"surge_1rad_s", cueing::Channel::kFx, 0, 0.05, 1.0},
                                         SineCase{"pitch_2rad_s", cueing::Channel::kQ, 4, 0.02, 2.0},
                                         SineCase{"yaw_1rad_s", cueing::Channel::kR, 5, 0.02, 1.0}),
                         [](const testing::TestParamInfo<SineCase>& i) { return std::string(i.param.name); });

TEST(MpcSaturation, DescribingFunctionGainFallsWhereConstraintsBind) {
  // Heave at 1 rad/s (no tilt can carry fz): 0.05 m/s^2 asks for 0.05 m of
  // travel (a / omega^2), inside every limit; 2 m/s^2 asks for 2 m against
  // the 0.3 m position limit, so the limits bind and the cue per unit input
  // is a fraction of the small one's.
  constexpr double kMaxRatio = 0.5;
  const SineCase c{"heave", cueing::Channel::kFz, 2, 0.05, 1.0};
  const auto small = Sine(c, 0.05), big = Sine(c, 2.0);
  EXPECT_FALSE(small.limited);
  EXPECT_TRUE(big.limited);
  EXPECT_GT(big.washout_limited_ticks, 0);
  EXPECT_LT(std::abs(big.response[2]), kMaxRatio * std::abs(small.response[2]))
      << std::abs(big.response[2]) << " vs " << std::abs(small.response[2]);
}

TEST(MpcOmct, PointsHaveNoAnalyticResponse) {
  const Fixture& f = Shipped();
  EXPECT_FALSE(cueing::HasLinearResponse(f.chain));
  EXPECT_THROW(cueing::LinearCueResponse(f.chain, nullptr, cueing::Channel::kP, 1.0), InputError);
  cueing::OmctDefinition def;
  def.frequencies = {1.0};
  def.settle_s = 3.0;
  def.window_s = 3.0;
  def.tests.push_back({"roll", cueing::Channel::kP, 3, {1}, 0.03});
  const auto points = cueing::RunOmct(def, f.chain, f.platform, /*actuator=*/false);
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    EXPECT_TRUE(std::isnan(p.analytic.real()));
    EXPECT_EQ(p.amplitude, 0.03);
    EXPECT_TRUE(std::isfinite(p.gain));
  }
}

TEST(MpcTune, PlannerChainIsRefusedNamingTheKey) {
  Shipped();  // registers type: mpc
  const std::string spec = testing::TempDir() + "tune-mpc.yaml";
  std::ofstream(spec) << "platform: " << kConfig << "/platform/simona.yaml\nchain: " << kConfig
                      << "/washout/mpc.yaml\nparameters:\n  - {path: scale.p, min: 0.2, max: 1}\n"
                      << "motion:\n  aircraft: [" << kConfig << "/tune/surge-steps.csv]\n";
  try {
    cueing::LoadTuneSpec(spec);
    FAIL() << "a type: mpc chain was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(spec), std::string::npos) << m;
    EXPECT_NE(m.find("key 'chain'"), std::string::npos) << m;
    EXPECT_NE(m.find("planner"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace cybercue::mpc
