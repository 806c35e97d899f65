// The washout fit (ident/washout_fit.h): Eq. (1)'s K and omega
// recovered by least squares from phi and phi_w, against analytic truth and
// against runs the task simulated with known conditions; the tolerance rule
// and the forcing's common period.
#include "cybercue/ident/washout_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cybercue/error.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/config/task_config.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::ident {
namespace {

constexpr double kDt = 0.01;            // s
constexpr size_t kSamples = 9000;       // 90 s
constexpr double kAnalyticTol = 2e-4;   // trapezoidal integral, O((w dt)^2)
constexpr double kSimulatedTol = 1e-3;  // the task's discretised washout
constexpr double kPeriodTol = 1e-9;     // s

struct Case {
  double K, omega;
};
void PrintTo(const Case& c, std::ostream* os) { *os << "K " << c.K << ", omega " << c.omega; }

class Analytic : public ::testing::TestWithParam<Case> {};

// phi = sum A_i sin(w_i t + p_i); phi_w = the steady state of K s/(s + omega)
// per sine plus a transient C exp(-omega t) (any C solves Eq. (1); here the
// one starting phi_w at 0.3 rad, so the initial state is not at rest).
TEST_P(Analytic, RecoversKAndOmega) {
  const Case c = GetParam();
  const double wm = 2.0 * std::numbers::pi / 81.92;
  const std::vector<double> n = {5, 6, 13, 23, 53, 139};
  const std::vector<double> amp = {0.012, 0.011, 0.008, 0.004, 0.0014, 0.0004};
  const std::vector<double> ph = {-0.27, 1.29, 6.09, -0.81, 2.02, 3.42};
  std::vector<double> phi(kSamples), phi_w(kSamples);
  double y0 = 0.0;
  std::vector<std::complex<double>> h(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const std::complex<double> s(0.0, n[i] * wm);
    h[i] = c.K * s / (s + c.omega);
    y0 += amp[i] * std::abs(h[i]) * std::sin(ph[i] + std::arg(h[i]));
  }
  const double C = 0.3 - y0;
  for (size_t k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * kDt;
    double p = 0.0, y = C * std::exp(-c.omega * t);
    for (size_t i = 0; i < n.size(); ++i) {
      const double w = n[i] * wm;
      p += amp[i] * std::sin(w * t + ph[i]);
      y += amp[i] * std::abs(h[i]) * std::sin(w * t + ph[i] + std::arg(h[i]));
    }
    phi[k] = p;
    phi_w[k] = y;
  }
  const WashoutEstimate e = EstimateWashout(phi, phi_w, kDt);
  EXPECT_NEAR(e.K, c.K, kAnalyticTol * std::max(1.0, c.K));
  EXPECT_NEAR(e.omega, c.omega, kAnalyticTol * std::max(1.0, c.omega));
  EXPECT_FALSE(e.no_motion());
}

INSTANTIATE_TEST_SUITE_P(Eq1, Analytic,
                         ::testing::Values(Case{1.0, 0.0}, Case{1.0, 0.5}, Case{0.5, 0.5}, Case{0.7, 0.3},
                                           Case{2.0, 1.5}, Case{0.2, 3.0}),
                         [](const auto& i) {  // k0_7_w0_3: K 0.7, omega 0.3 rad/s
                           std::ostringstream o;
                           o << "k" << i.param.K << "_w" << i.param.omega;
                           std::string s = o.str();
                           for (char& ch : s)
                             if (ch == '.') ch = '_';
                           return s;
                         });

TEST(WashoutFit, ZeroPhiWIsNoMotion) {
  std::vector<double> phi(kSamples), phi_w(kSamples, 0.0);
  for (size_t k = 0; k < kSamples; ++k) phi[k] = 0.01 * std::sin(0.4 * static_cast<double>(k) * kDt);
  const WashoutEstimate e = EstimateWashout(phi, phi_w, kDt);
  EXPECT_TRUE(e.no_motion());
  EXPECT_TRUE(std::isnan(e.omega));
  EXPECT_EQ(DescribeWashout(e), "no motion");
}

// Runs the task flew (the shipped config, its washout chain and platform):
// the fit recovers the condition each was flown with.
class Simulated : public ::testing::TestWithParam<std::string> {};

TEST_P(Simulated, RecoversTheRunsCondition) {
  const auto cfg = config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  const auto cond = config::ResolveCondition(cfg, GetParam());
  task::RollTrackingTask tk(cfg.task, cond, config::DefaultMotionSetup());
  // A stick that moves (so phi differs from the forcing alone): a proportional
  // pilot without delay, u = 1.2 e.
  struct Gain final : task::StickSource {
    void Reset() override {}
    double Next(const task::Observation& o) noexcept override { return 1.2 * o.e; }
  } stick;
  const auto rows = task::RunOffline(tk, stick, cfg.task.ticks());
  std::vector<double> phi, phi_w;
  for (const auto& r : rows) {
    phi.push_back(r.phi);
    phi_w.push_back(r.phi_w);
  }
  const WashoutEstimate e = EstimateWashout(phi, phi_w, cfg.task.dt);
  if (washout::IsNoMotion(cond)) {
    EXPECT_TRUE(e.no_motion());
    return;
  }
  EXPECT_NEAR(e.K, cond.K, kSimulatedTol);
  EXPECT_NEAR(e.omega, cond.omega, kSimulatedTol);
}

INSTANTIATE_TEST_SUITE_P(Conditions, Simulated,
                         ::testing::Values("no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one", "k0.7-w0.3"),
                         [](const auto& i) {
                           std::string s = i.param;
                           for (char& ch : s)
                             if (ch == '-' || ch == '.') ch = '_';
                           return s;
                         });

// The seed's four conditions are told apart; a small (1 %) perturbation is not.
TEST(WashoutFit, ToleranceSeparatesTheSeedConditions) {
  const std::vector<WashoutEstimate> seed = {{0.0, std::nan(""), 0}, {0.5, 0.5, 0}, {1.0, 0.5, 0}, {1.0, 0.0, 0}};
  for (size_t i = 0; i < seed.size(); ++i)
    for (size_t j = 0; j < seed.size(); ++j) EXPECT_EQ(SameWashout(seed[i], seed[j]), i == j) << i << " " << j;
  EXPECT_TRUE(SameWashout({1.0, 0.5, 0}, {1.01, 0.505, 0}));
  EXPECT_TRUE(SameWashout({1.0, 0.0, 0}, {0.99, 0.01, 0}));
}

TEST(WashoutFit, MismatchNamesBothFilesAndTheirWashouts) {
  try {
    CheckSameWashout({"a.csv", "b.csv", "c.csv"}, {{1.0, 0.5, 0}, {1.0, 0.5, 0}, {1.0, 0.0, 0}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("a.csv (K 1, omega 0.5 rad/s)"), std::string::npos) << m;
    EXPECT_NE(m.find("c.csv (K 1, omega 0 rad/s)"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// The window rule's period: Table 1's sines are harmonics n = 5..229 of
// 2 pi/81.92 rad/s with no common divisor, so their common period is 81.92 s;
// the lowest sine alone repeats every 81.92/5 s.
TEST(ForcingPeriod, Table1CommonPeriodIsTheBasePeriod) {
  const auto cfg = config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  std::vector<double> w = cfg.task.target.omega;
  w.insert(w.end(), cfg.task.disturbance.omega.begin(), cfg.task.disturbance.omega.end());
  EXPECT_NEAR(ForcingCommonPeriod(w), 81.92, kPeriodTol);
  const double wm = 2.0 * std::numbers::pi / 81.92;
  EXPECT_NEAR(ForcingCommonPeriod({5 * wm}), 81.92 / 5, kPeriodTol);
  EXPECT_NEAR(ForcingCommonPeriod({10 * wm, 15 * wm}), 81.92 / 5, kPeriodTol);
}

}  // namespace
}  // namespace cybercue::ident
