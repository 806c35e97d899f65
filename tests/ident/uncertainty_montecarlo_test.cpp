// Monte Carlo check of the reported standard errors (docs/identification.md).
// Disabled by default (about 25 s); run with
//   build/bin/ident_uncertainty_montecarlo_test
// 10 replications of five averaged remnant runs per condition, local search
// from the truth; compares the spread of the estimates with the mean reported
// standard errors, for plain output error (AR 0) and the AR(1) noise model.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

TEST(UncertaintyMonteCarlo, SpreadVersusStdErrors) {
  const auto cfg = test::Config();
  for (std::string c : {"k0.5-w0.5", "k1-w0.5"}) {
    auto p = test::TruePilot(c);
    p.remnant.K_n = test::RemnantGain80(c);
    const int R = 10;
    for (int arq : {0, 1}) {
      std::vector<std::array<double, kNumParams>> est;
      std::array<double, kNumParams> se{}, sew{};
      for (int rep = 0; rep < R; ++rep) {
        std::vector<RunSignals> v;
        for (int i = 0; i < 5; ++i) v.push_back(test::SimulateRun(cfg, c, p, 0.01, 1, 1000 + 10 * rep + i, true));
        Options o;
        o.global_search = false;
        o.initial = p;
        o.noise_ar_order = arq;
        const auto r = Identify(v, o);
        est.push_back(test::ParamArray(r.params));
        for (int i = 0; i < kNumParams; ++i) {
          se[i] += r.std_errors[i] / R;
          sew[i] += r.std_errors_white[i] / R;
        }
      }
      std::printf("%s, noise AR order %d\n", c.c_str(), arq);
      const auto t = test::ParamArray(p);
      for (int i = 0; i < kNumParams; ++i) {
        double m = 0, s2 = 0;
        for (auto& e : est) m += e[i] / R;
        for (auto& e : est) s2 += (e[i] - m) * (e[i] - m) / (R - 1);
        const double sd = std::sqrt(s2);
        std::printf("  %-8s true %8.4f bias %+8.4f  sd %8.4g  se %8.4g  se(white CRB) %8.4g\n", kParamNames[i], t[i],
                    m - t[i], sd, se[i], sew[i]);
        if (arq == 1 && sd > 0.0) {
          // With R = 10 the spread itself is only known to about +-25 %: the
          // coloured-noise standard errors must agree with it within a factor
          // of 2, and the mean must sit within 3 standard errors of the mean.
          constexpr double kSeRatioTol = 2.0;
          EXPECT_LT(se[i] / sd, kSeRatioTol) << c << " " << kParamNames[i];
          EXPECT_GT(se[i] / sd, 1.0 / kSeRatioTol) << c << " " << kParamNames[i];
          EXPECT_LT(std::abs(m - t[i]), 3.0 * sd / std::sqrt(static_cast<double>(R)) + 1e-12)
              << c << " " << kParamNames[i] << " bias";
        }
      }
    }
  }
}

}  // namespace
}  // namespace cybercue::ident
