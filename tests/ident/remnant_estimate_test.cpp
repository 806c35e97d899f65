// The remnant estimate (ident::EstimateRemnant and
// Result::remnant): K_n, T_n with standard errors and the remnant's share of
// var(u), against the simulated pilot's remnant (pilot::Remnant, the process
// SimulatedPilot injects) alone and in the closed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cybercue/ident/identifier.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kDt = 0.01;         // s
constexpr size_t kWindow = 8192;     // samples
constexpr double kSigmas = 3.0;      // estimates within 3 reported standard errors
constexpr int kReplications = 40;    // Monte Carlo of the standard errors
constexpr double kSeRatioTol = 0.3;  // observed spread / reported SE within 1 +- 0.3 (40 replications)
// Closed-loop share of var(u): relative. The remnant also drives e through
// the loop, so the fitted model explains a little of it (measured: 1.6 of
// 50.9 points at one-to-one, 3 % relative); the residual's share is that much low.
constexpr double kShareRelTol = 0.05;

std::vector<double> RemnantSamples(const pilot::RemnantParams& p, uint64_t seed, size_t n) {
  pilot::Remnant r(p, kDt, seed);
  std::vector<double> x(n + 500);
  for (double& v : x) v = r.Step();
  return {x.begin() + 500, x.end()};  // stationary
}

// The remnant alone: the estimates scatter around the truth as the reported
// standard errors say.
TEST(RemnantEstimate, RecoversTheSimulatedPilotsRemnant) {
  const pilot::RemnantParams truth{0.0145, 0.2};
  std::vector<double> kn, tn, se_kn, se_tn;
  int within = 0;
  for (int i = 0; i < kReplications; ++i) {
    const auto n = RemnantSamples(truth, 1000 + static_cast<uint64_t>(i), kWindow);
    const RemnantEstimate e = EstimateRemnant(n, kDt, 1.0);
    ASSERT_TRUE(e.valid);
    kn.push_back(e.K_n);
    tn.push_back(e.T_n);
    se_kn.push_back(e.se_K_n);
    se_tn.push_back(e.se_T_n);
    within += std::abs(e.K_n - truth.K_n) < kSigmas * e.se_K_n && std::abs(e.T_n - truth.T_n) < kSigmas * e.se_T_n;
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  auto sd = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  EXPECT_GE(within, kReplications - 2);
  EXPECT_NEAR(mean(kn), truth.K_n, kSigmas * mean(se_kn) / std::sqrt(kReplications));
  EXPECT_NEAR(mean(tn), truth.T_n, kSigmas * mean(se_tn) / std::sqrt(kReplications));
  EXPECT_NEAR(sd(kn) / mean(se_kn), 1.0, kSeRatioTol);
  EXPECT_NEAR(sd(tn) / mean(se_tn), 1.0, kSeRatioTol);
}

TEST(RemnantEstimate, WhiteResidualHasNoFirstOrderLag) {
  std::vector<double> w(kWindow);
  for (size_t k = 0; k < w.size(); ++k) w[k] = (k % 2 ? 1.0 : -1.0);  // a = -1
  EXPECT_FALSE(EstimateRemnant(w, kDt, 1.0).valid);
}

// The closed loop: the identifier's residual is the remnant the simulated
// pilot injected (u = Hpv e - Hpm phi_w + n), so K_n, T_n and the share of
// var(u) match it. Averaging N runs divides the remnant's variance by N.
struct Case {
  std::string condition;
  int runs;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.condition << ", " << c.runs << (c.runs == 1 ? " run" : " runs");
}

class ClosedLoop : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedLoop, MatchesTheInjectedRemnant) {
  const Case c = GetParam();
  const auto cfg = test::Config();
  auto p = test::TruePilot(c.condition);
  p.remnant.K_n = 0.0145;  // the seed's difficulty: single-run VAF near 45-60 %
  std::vector<RunSignals> runs;
  std::vector<std::vector<double>> injected;
  for (int i = 0; i < c.runs; ++i) {
    const uint64_t seed = 40 + static_cast<uint64_t>(i);
    runs.push_back(test::SimulateRun(cfg, c.condition, p, kDt, 1, seed, true));
    // The same remnant sequence SimulatedPilot drew (same parameters and seed).
    pilot::Remnant r(p.remnant, kDt, seed);
    std::vector<double> n(runs.back().t.size());
    for (double& v : n) v = r.Step();
    injected.push_back(n);
  }
  const Result res = Identify(runs);
  ASSERT_TRUE(res.remnant.valid);
  // Truth: the injected remnant of the averaged data over the window, and its
  // share of var(u) there.
  const size_t n = runs[0].t.size(), wb = n - kWindow;
  std::vector<double> nbar(kWindow, 0.0), ubar(kWindow, 0.0);
  for (int i = 0; i < c.runs; ++i)
    for (size_t k = 0; k < kWindow; ++k) {
      nbar[k] += injected[static_cast<size_t>(i)][wb + k] / c.runs;
      ubar[k] += runs[static_cast<size_t>(i)].u[wb + k] / c.runs;
    }
  auto var = [](const std::vector<double>& x) {
    double m = 0, s = 0;
    for (double v : x) m += v;
    m /= static_cast<double>(x.size());
    for (double v : x) s += (v - m) * (v - m);
    return s / static_cast<double>(x.size());
  };
  const double true_share = 100.0 * var(nbar) / var(ubar);
  const double true_kn = p.remnant.K_n / std::sqrt(static_cast<double>(c.runs));
  RecordProperty("K_n", std::to_string(res.remnant.K_n));
  RecordProperty("T_n", std::to_string(res.remnant.T_n));
  EXPECT_NEAR(res.remnant.K_n, true_kn, kSigmas * res.remnant.se_K_n)
      << "K_n " << res.remnant.K_n << " +- " << res.remnant.se_K_n;
  EXPECT_NEAR(res.remnant.T_n, p.remnant.T_n, kSigmas * res.remnant.se_T_n)
      << "T_n " << res.remnant.T_n << " +- " << res.remnant.se_T_n;
  EXPECT_NEAR(res.remnant.K_n_single_run, p.remnant.K_n,
              kSigmas * res.remnant.se_K_n * std::sqrt(static_cast<double>(c.runs)));
  EXPECT_NEAR(res.remnant.share_of_var_u, true_share, kShareRelTol * true_share);
  std::printf(
      "%s, %d run(s): K_n %.5f +- %.5f (true %.5f), T_n %.4f +- %.4f s (true %.2f), share %.2f %% (true %.2f %%)\n",
      c.condition.c_str(), c.runs, res.remnant.K_n, res.remnant.se_K_n, true_kn, res.remnant.T_n, res.remnant.se_T_n,
      p.remnant.T_n, res.remnant.share_of_var_u, true_share);
}

INSTANTIATE_TEST_SUITE_P(Conditions, ClosedLoop,
                         ::testing::Values(Case{"no-motion", 1}, Case{"k0.5-w0.5", 1}, Case{"one-to-one", 1},
                                           Case{"k1-w0.5", 5}),
                         [](const auto& i) {
                           std::string s = i.param.condition + "_" + std::to_string(i.param.runs) + "runs";
                           for (char& ch : s)
                             if (ch == '-' || ch == '.') ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace cybercue::ident
