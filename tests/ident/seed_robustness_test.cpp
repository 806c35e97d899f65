// Speed and robustness: the global search reaches the same optimum in at
// least 19 of 20 seeds (7-parameter model, 8192 samples, one run with remnant).
#include <gtest/gtest.h>

#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

TEST(SeedRobustness, SameOptimumIn19Of20Seeds) {
  const auto cfg = test::Config();
  auto p = test::TruePilot("k0.5-w0.5");
  p.remnant.K_n = test::RemnantGain80("k0.5-w0.5");
  const Data d = PrepareData({test::SimulateRun(cfg, "k0.5-w0.5", p, 0.01, 1, 7, true)}, Options{});
  std::vector<Result> rs;
  double best = 1e300;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Options o;
    o.seed = seed;
    rs.push_back(Identify(d, o));
    best = std::min(best, rs.back().residual_variance);
  }
  int same = 0;
  const auto ref = std::min_element(
      rs.begin(), rs.end(), [](const Result& a, const Result& b) { return a.residual_variance < b.residual_variance; });
  for (const auto& r : rs) {
    bool ok = r.residual_variance <= best * (1.0 + 1e-6);
    const auto x = test::ParamArray(r.params), y = test::ParamArray(ref->params);
    for (int i = 0; i < kNumParams; ++i) ok = ok && std::abs(x[i] - y[i]) <= 1e-3 * std::abs(y[i]);
    same += ok;
  }
  RecordProperty("same_optimum_of_20", same);
  EXPECT_GE(same, 19);
  // Reproducible: the same seed gives the same result.
  Options o;
  o.seed = 5;
  const Result again = Identify(d, o);
  EXPECT_EQ(again.params.K_v, rs[4].params.K_v);
  EXPECT_EQ(again.evaluations, rs[4].evaluations);
}

}  // namespace
}  // namespace cybercue::ident
