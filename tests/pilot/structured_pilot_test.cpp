// The simulated pilot of any pilot-model structure (pilot::StructuredPilot):
// on the seed's structure it is the seed's SimulatedPilot to the last bit;
// a lag-lead channel's response is the analytic
// K (1 + j w T_L)/(1 + j w T_I) e^(-j w tau) Hnm(j w); and its stick follows
// that response at steady state for a sine error.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "cybercue/config/model_file.h"
#include "cybercue/pilot/model_structure.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::pilot {
namespace {

constexpr double kResponseTol = 1e-12;    // relative, rational function evaluation
constexpr double kSteadyStateTol = 2e-3;  // relative, first-order hold at 100 Hz, 1 rad/s

ModelStructure Load(const char* f) { return config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/" + f); }

std::vector<double> Values(const ModelStructure& m, const PilotParams& p) {
  std::vector<double> v = m.Starts();
  auto set = [&](const char* n, double x) {
    if (m.Find(n) >= 0) v[static_cast<size_t>(m.Find(n))] = x;
  };
  set("K_v", p.K_v);
  set("T_L", p.T_L);
  set("tau_v", p.tau_v);
  set("K_m", p.K_m);
  set("tau_m", p.tau_m);
  set("omega_nm", p.omega_nm);
  set("zeta_nm", p.zeta_nm);
  return v;
}

TEST(StructuredPilot, Fig4IsTheSeedPilotBitForBit) {
  const ModelStructure m = Load("fig4.yaml");
  PilotParams p;
  p.K_v = 1.8;
  p.T_L = 0.22;
  p.K_m = 2.0;
  p.remnant = {0.0055, 0.2};
  SimulatedPilot seed(p, 0.01, 9, true);
  StructuredPilot s(m, Values(m, p), p.remnant, 0.01, 9, true);
  task::Observation o;
  for (int k = 0; k < 3000; ++k) {
    o.k = k;
    o.t = 0.01 * k;
    o.e = 0.3 * std::sin(1.3 * o.t) + 0.1 * std::sin(7.1 * o.t);
    o.phi_w = 0.2 * std::sin(0.9 * o.t + 0.4);
    const double a = seed.Next(o), b = s.Next(o);
    ASSERT_EQ(a, b) << "tick " << k;
  }
}

TEST(StructuredPilot, LagLeadResponseIsAnalytic) {
  const ModelStructure m = Load("lead-lag.yaml").WithoutMotion();
  std::vector<double> v = m.Starts();
  auto at = [&](const char* n) -> double& { return v[static_cast<size_t>(m.Find(n))]; };
  at("K_v") = 4.0;
  at("T_L") = 0.3;
  at("T_I") = 2.5;
  at("tau_v") = 0.25;
  at("omega_nm") = 10.0;
  at("zeta_nm") = 0.3;
  const std::complex<double> j(0.0, 1.0);
  for (double w : {0.1, 1.0, 3.0, 12.0}) {
    const auto hnm = 100.0 / (-w * w + 2.0 * 0.3 * 10.0 * j * w + 100.0);
    const auto want = 4.0 * (1.0 + j * w * 0.3) / (1.0 + j * w * 2.5) * std::exp(-j * w * 0.25) * hnm;
    const auto got = ChannelResponse(m, m.visual_channel(), v, w);
    EXPECT_LE(std::abs(got - want), kResponseTol * std::abs(want)) << w;
  }
  // The simulated stick for e = sin(t), after the lag has settled (60 s),
  // is |H| sin(t + arg H).
  StructuredPilot s(m, v, {0.0, 0.2}, 0.01, 1, false);
  const double w = 1.0;
  const auto h = ChannelResponse(m, m.visual_channel(), v, w);
  task::Observation o;
  double worst = 0.0;
  for (int k = 0; k < 8000; ++k) {
    o.t = 0.01 * k;
    o.e = std::sin(w * o.t);
    const double u = s.Next(o);
    if (o.t > 60.0) worst = std::max(worst, std::abs(u - std::abs(h) * std::sin(w * o.t + std::arg(h))));
  }
  EXPECT_LE(worst, kSteadyStateTol * std::abs(h));
}

TEST(StructuredPilot, RefusesBadValues) {
  const ModelStructure m = Load("lead-lag.yaml");
  std::vector<double> v = m.Starts();
  v[static_cast<size_t>(m.Find("tau_v"))] = -0.1;
  EXPECT_THROW(StructuredPilot(m, v, {}, 0.01, 1, false), std::invalid_argument);
  EXPECT_THROW(StructuredPilot(m, std::vector<double>(2, 1.0), {}, 0.01, 1, false), std::invalid_argument);
}

}  // namespace
}  // namespace cybercue::pilot
