// The complete classical chain's stages (washout/chain.h) against analytic
// values: scaling and limiting, the transfer to the reference point, the
// rotation of specific force with gravity, the Euler-rate transform, the
// translational high-pass of every order, and the whole classical.yaml chain
// against its linearised MIMO frequency response (cueing/linear_response.h).
#include <cmath>
#include <array>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "cybercue/config/chain_file.h"
#include "cybercue/cueing/linear_response.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/washout/chain.h"

namespace cybercue::washout {
namespace {

constexpr double kDt = 0.01;
constexpr double kExact = 1e-12;  // closed-form stages: rounding only

ChainSpec FromYaml(const std::string& text) {
  auto m = io::YamlMap::FromString(text, "test.yaml");
  return config::ChainSpecFromYaml(m);
}

TEST(FrameStageTest, GravityTermOfATiltedCabin) {
  // Roll held at phi0 by a gain channel; ay and az read out through gain
  // channels: a = Rx(phi0) (0, k fy, -g) + (0, 0, g).
  const auto spec = FromYaml(
      "scale: {fy: 0.5}\n"
      "channels:\n"
      "  - {name: r, input: phi, output: roll, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: y, input: ay, output: y, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: z, input: az, output: z, blocks: [{type: gain, k: 1}]}\n");
  WashoutChain chain(spec, kDt);
  for (double phi0 : {0.0, 0.1, -0.3, 0.7}) {
    AircraftMotion m;
    m.phi = phi0;
    m.fy = 1.0;
    const Pose p = chain.Step(m);
    EXPECT_NEAR(p[kY], 0.5 * std::cos(phi0) + kGravity * std::sin(phi0), kExact) << phi0;
    EXPECT_NEAR(p[kZ], 0.5 * std::sin(phi0) - kGravity * std::cos(phi0) + kGravity, kExact) << phi0;
  }
}

TEST(FrameStageTest, EulerRateTransformUsesTheLastAttitude) {
  const auto spec = FromYaml(
      "channels:\n"
      "  - {name: r, input: phi, output: roll, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: t, input: theta, output: pitch, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: a, input: phi_dot, output: x, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: b, input: theta_dot, output: y, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: c, input: psi_dot, output: z, blocks: [{type: gain, k: 1}]}\n");
  WashoutChain chain(spec, kDt);
  const double phi = 0.4, th = -0.3, p = 0.2, q = -0.1, r = 0.3;
  AircraftMotion m;
  m.phi = phi;
  m.theta = th;
  m.p = p;
  m.q = q;
  m.r = r;
  Pose out = chain.Step(m);  // attitude of the last tick is still level here
  EXPECT_NEAR(out[kX], p, kExact);
  EXPECT_NEAR(out[kY], q, kExact);
  EXPECT_NEAR(out[kZ], r, kExact);
  out = chain.Step(m);
  EXPECT_NEAR(out[kX], p + (q * std::sin(phi) + r * std::cos(phi)) * std::tan(th), kExact);
  EXPECT_NEAR(out[kY], q * std::cos(phi) - r * std::sin(phi), kExact);
  EXPECT_NEAR(out[kZ], (q * std::sin(phi) + r * std::cos(phi)) / std::cos(th), kExact);
}

TEST(FrameStageTest, ScalingLimitingAndTheirActivity) {
  const auto spec = FromYaml(
      "scale: {fx: 0.5, q: 2.0}\nlimit: {fx: 1.0, q: 0.3}\n"
      "channels:\n"
      "  - {name: a, input: fx_s, output: x, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: b, input: q_s, output: y, blocks: [{type: gain, k: 1}]}\n");
  WashoutChain chain(spec, kDt);
  AircraftMotion m;
  m.fx = 1.5;
  m.q = 0.1;
  Pose p = chain.Step(m);
  EXPECT_DOUBLE_EQ(p[kX], 0.75);
  EXPECT_DOUBLE_EQ(p[kY], 0.2);
  EXPECT_FALSE(chain.nonlinear_active());
  m.fx = -3.0;
  m.q = 0.2;
  p = chain.Step(m);
  EXPECT_DOUBLE_EQ(p[kX], -1.0);
  EXPECT_DOUBLE_EQ(p[kY], 0.3);
  EXPECT_TRUE(chain.nonlinear_active());
}

TEST(FrameStageTest, TransferToTheReferencePoint) {
  // f_ref = f + w_dot x r + w x (w x r), written out by hand for r = (1, 0, -1).
  const auto spec = FromYaml(
      "pilot_reference_point: {aircraft: [1.0, 0.0, -1.0]}\n"
      "channels:\n"
      "  - {name: a, input: fx, output: x, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: b, input: fy, output: y, blocks: [{type: gain, k: 1}]}\n"
      "  - {name: c, input: fz, output: z, blocks: [{type: gain, k: 1}]}\n");
  WashoutChain chain(spec, kDt);
  AircraftMotion m;
  m.fx = 0.1;
  m.q_dot = 2.0;  // w_dot x r = (0,2,0) x (1,0,-1) = (-2, 0, -2)
  m.r = 0.5;      // w x (w x r): w x r = (0,0,.5) x (1,0,-1) = (0, 0.5, 0); w x that = (-0.25, 0, 0)
  const Pose p = chain.Step(m);
  EXPECT_NEAR(p[kX], 0.1 - 2.0 - 0.25, kExact);
  EXPECT_NEAR(p[kY], 0.0, kExact);
  EXPECT_NEAR(p[kZ], -2.0, kExact);
}

TEST(FrameStageTest, RotationalChannelCannotReadTheRotatedForce) {
  try {
    (void)FromYaml("channels:\n  - {name: r, input: ay, output: roll, blocks: [{type: gain, k: 1}]}\n");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("channels[0].input"), std::string::npos) << e.what();
  }
}

TEST(FrameStageTest, BadShapingKeysAreOneLineErrorsNamingTheKey) {
  struct Bad {
    const char* text;
    const char* key;
  };
  const std::string ch = "channels:\n  - {name: r, input: p_s, output: roll, blocks: [{type: gain, k: 1}]}\n";
  for (const Bad& b :
       {Bad{"scale: {fw: 0.5}\n", "fw"}, Bad{"limit: {p: 0.0}\n", "limit.p"}, Bad{"limit: {q: -1.0}\n", "limit.q"},
        Bad{"scale: {r: .nan}\n", "scale.r"}, Bad{"pilot_reference_point: {cabin: [0, 0]}\n", "cabin"},
        Bad{"pilot_reference_point: {seat: [0, 0, 0]}\n", "seat"}}) {
    try {
      (void)FromYaml(b.text + ch);
      ADD_FAILURE() << "no error for " << b.text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("test.yaml"), std::string::npos) << what;
      EXPECT_NE(what.find(b.key), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

using cueing::Complex;

// Drives `chain` with `motion(t)` for settle + window seconds and returns the
// complex amplitude of every pose DOF relative to `input(t)`, by the OMCT's
// least-squares sine fit (cueing::SineFit) over whole cycles.
template <class Motion, class Input>
std::array<Complex, 6> SteadyResponse(WashoutChain& chain, double omega, Motion motion, Input input, bool* nonlinear) {
  const double period = 2 * std::numbers::pi / omega;
  const auto first = static_cast<int>(std::llround(std::ceil(60.0 / period) * period / kDt));
  const auto count = static_cast<int>(std::llround(std::max(1.0, std::ceil(10.0 / period)) * period / kDt));
  std::vector<double> t, u;
  std::vector<std::vector<double>> y(6);
  *nonlinear = false;
  for (int k = 0; k < first + count; ++k) {
    const double tk = k * kDt;
    const Pose p = chain.Step(motion(tk));
    *nonlinear = *nonlinear || chain.nonlinear_active();
    if (k < first) continue;
    t.push_back(tk);
    u.push_back(input(tk));
    for (int i = 0; i < 6; ++i) y[static_cast<size_t>(i)].push_back(p[i]);
  }
  const Complex cu = cueing::SineFit(t, u, omega);
  std::array<Complex, 6> h;
  for (int i = 0; i < 6; ++i) h[static_cast<size_t>(i)] = cueing::SineFit(t, y[static_cast<size_t>(i)], omega) / cu;
  return h;
}

// FOH discretisation of a sine: gain error ~ (w dt)^2 / 12 (8e-4 at 10 rad/s).
constexpr double kRelTol = 2e-3;
constexpr double kPhaseTolDeg = 0.2;

void ExpectClose(Complex got, Complex want, const std::string& what) {
  ASSERT_GT(std::abs(want), 0.0) << what;
  EXPECT_NEAR(std::abs(got) / std::abs(want), 1.0, kRelTol) << what;
  EXPECT_NEAR(std::arg(got / want) * 180 / std::numbers::pi, 0.0, kPhaseTolDeg) << what;
}

class TranslationalHighPassTest : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(TranslationalHighPassTest, SurgeMatchesScaledHighPassOverDoubleIntegrator) {
  const auto [order, omega] = GetParam();
  std::string hp = "{type: high_pass, order: " + std::to_string(order) + ", omega: 2.5";
  if (order >= 2) hp += ", zeta: 0.7";
  if (order == 3) hp += ", omega_b: 0.25";
  hp += "}";
  const auto spec = FromYaml("scale: {fx: 0.6}\nchannels:\n  - {name: s, input: ax, output: x, blocks: [" + hp +
                             ", {type: integrator}, {type: integrator}]}\n");
  WashoutChain chain(spec, kDt);
  constexpr double kA = 0.5;  // m/s^2
  bool nonlinear = false;
  const auto h = SteadyResponse(
      chain, omega,
      [omega](double t) {
        AircraftMotion m;
        m.fx = kA * std::sin(omega * t);
        return m;
      },
      [omega](double t) { return kA * std::sin(omega * t); }, &nonlinear);
  // Analytic: x / fx = 0.6 H_hp(j w) / (j w)^2 (level cabin: a_x = f_sx).
  const Complex s(0, omega);
  HighPassParams p{order, 2.5, 0.7, 0.25, 1.0};
  const Complex want = 0.6 * signal::FrequencyResponse(HighPass::Tf(p), omega) / (s * s);
  ExpectClose(h[kX], want, "order " + std::to_string(order));
  EXPECT_FALSE(nonlinear);
}

INSTANTIATE_TEST_SUITE_P(OrdersAndFrequencies, TranslationalHighPassTest,
                         ::testing::Combine(::testing::Values(1, 2, 3), ::testing::Values(0.3, 1.0, 3.0, 10.0)),
                         [](const auto& info) {
                           std::string n = "order" + std::to_string(std::get<0>(info.param)) + "_w" +
                                           std::to_string(static_cast<int>(std::get<1>(info.param) * 10));
                           return n;
                         });

// The whole classical.yaml chain (tilt coordination, the gravity term, Euler
// rates) against its linearised MIMO response, small inputs (limits idle).
class ClassicalLinearTest : public ::testing::TestWithParam<double> {};

TEST_P(ClassicalLinearTest, SurgeAndRollMatchTheLinearisedChain) {
  const double omega = GetParam();
  const auto spec = config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/classical.yaml");
  {
    WashoutChain chain(spec, kDt);
    constexpr double kA = 0.05;  // m/s^2: the tilt stays below its 3 deg/s
    bool nonlinear = true;
    const auto h = SteadyResponse(
        chain, omega,
        [omega](double t) {
          AircraftMotion m;
          m.fx = kA * std::sin(omega * t);
          return m;
        },
        [omega](double t) { return kA * std::sin(omega * t); }, &nonlinear);
    EXPECT_FALSE(nonlinear);
    const auto want = cueing::LinearPoseResponse(spec, cueing::Channel::kFx, omega);
    ExpectClose(h[kX], want[kX], "surge x");
    ExpectClose(h[kPitch], want[kPitch], "surge tilt");
    // The tilt's gravity component is taken out of the surge channel: with
    // it ignored the response would differ (the check is not vacuous).
    const Complex s(0, omega);
    const Complex naive = 0.6 * signal::FrequencyResponse(ChannelTf(spec.channels[0]), omega);
    EXPECT_GT(std::abs(naive - want[kX]) / std::abs(want[kX]), 10 * kRelTol);
  }
  {
    WashoutChain chain(spec, kDt);
    constexpr double kA = 0.05;  // rad/s
    bool nonlinear = true;
    const auto h = SteadyResponse(
        chain, omega,
        [omega](double t) {
          AircraftMotion m;
          m.p = kA * std::cos(omega * t);
          m.phi = kA / omega * std::sin(omega * t);
          return m;
        },
        [omega](double t) { return kA * std::cos(omega * t); }, &nonlinear);
    EXPECT_FALSE(nonlinear);
    const auto want = cueing::LinearPoseResponse(spec, cueing::Channel::kP, omega);
    ExpectClose(h[kRoll], want[kRoll], "roll");
    ExpectClose(h[kY], want[kY], "roll -> sway through gravity");
  }
}

INSTANTIATE_TEST_SUITE_P(Frequencies, ClassicalLinearTest, ::testing::Values(0.2, 0.5, 1.0, 2.0, 5.0),
                         [](const auto& info) { return "w" + std::to_string(static_cast<int>(info.param * 10)); });

TEST(ClassicalChainTest, SustainedSurgeIsCuedByTiltAndRateLimited) {
  // A large sustained fx: the tilt rate limit acts (and is reported), the
  // tilt settles at 0.6 fx / g and the surge position returns to neutral.
  WashoutChain chain(config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/classical.yaml"), kDt);
  bool limited = false;
  Pose p;
  for (int k = 0; k < 12000; ++k) {
    AircraftMotion m;
    m.fx = 2.0;
    p = chain.Step(m);
    limited = limited || chain.nonlinear_active();
  }
  EXPECT_TRUE(limited);
  EXPECT_NEAR(p[kPitch], 0.6 * 2.0 / kGravity, 1e-6);
  EXPECT_NEAR(p[kX], 0.0, 1e-5);
}

}  // namespace
}  // namespace cybercue::washout
