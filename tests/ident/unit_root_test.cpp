// The AR(1) noise model near a unit root (identifier.h, NoiseModelChoice):
// a simulated pilot whose remnant is slow enough (T_n = 3 s, sampled pole
// exp(-0.01/3) = 0.9967) to push the fitted a to ~1 is detected, plain
// output error is fitted and reported beside the AR fit, and the rule (the
// describing function at the forcing frequencies, which the remnant does not
// bias) chooses the fit that recovers the pilot; output error's higher VAF is
// shown not to be the better model.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cybercue/ident/frf.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/ident/result_io.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kSlowTn = 3.0;  // s, remnant time constant (the seed's pilots: 0.2 s)
constexpr double kSeTol = 3.0;   // chosen estimates within 3 standard errors of the truth

struct Case {
  const char* condition;
  uint64_t seed;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.condition << " seed " << c.seed; }

class SlowRemnant : public ::testing::TestWithParam<Case> {};

TEST_P(SlowRemnant, UnitRootDetectedBothReportedBetterChosen) {
  const auto& c = GetParam();
  pilot::PilotParams truth = test::TruePilot(c.condition);
  truth.remnant.T_n = kSlowTn;
  // The same stationary remnant variance as the ~80 % VAF pilot at 0.2 s.
  truth.remnant.K_n = test::RemnantGain80(c.condition) * std::sqrt(kSlowTn / 0.2);
  Options o;  // the forcing table: the two fits are compared at its frequencies
  ApplyTaskForcing(&o, test::Config().task);
  const Data d = PrepareData({test::SimulateRun(test::Config(), c.condition, truth, 0.01, 1, c.seed, true)}, o);
  const Result r = Identify(d, o);
  const NoiseModelChoice& nm = r.noise_model;
  ASSERT_EQ(nm.ar.size(), 1u);
  EXPECT_GE(nm.ar[0], 0.98);
  EXPECT_TRUE(nm.unit_root);
  EXPECT_NEAR(nm.unit_root_threshold, std::exp(-0.01 / kUnitRootTimeConstant), 1e-15);
  ASSERT_TRUE(nm.alternative.has_value());

  // The rule: the smaller describing-function error, recomputed here from
  // the frf estimates and the two fits' parameters.
  const bool motion = r.model == ModelKind::kMultimodal;
  const pilot::PilotParams ar_fit = nm.chosen == "ar" ? r.params : nm.alternative->params;
  const pilot::PilotParams oe_fit = nm.chosen == "ar" ? nm.alternative->params : r.params;
  const auto pts = EstimateFrf(d, o.target_omega, o.disturbance_omega);
  auto median_error = [&](const pilot::PilotParams& p) {
    std::vector<double> e;
    for (const auto& q : pts) {
      e.push_back(std::abs(pilot::Hpv(p, q.omega) - q.hpv) / std::abs(q.hpv));
      if (motion) e.push_back(std::abs(pilot::Hpm(p, q.omega) - q.hpm) / std::abs(q.hpm));
    }
    std::sort(e.begin(), e.end());
    return 0.5 * (e[e.size() / 2 - 1] + e[e.size() / 2]);  // an even count: 20 or 40
  };
  EXPECT_NEAR(nm.df_error_ar, median_error(ar_fit), 1e-12);
  EXPECT_NEAR(nm.df_error_output_error, median_error(oe_fit), 1e-12);
  EXPECT_EQ(nm.chosen, nm.df_error_output_error < nm.df_error_ar ? "output_error" : "ar");
  EXPECT_NE(nm.reason.find("chosen"), std::string::npos) << nm.reason;

  // Here the AR model is the truth: it is chosen and recovers the pilot;
  // output error has the higher VAF but a K_v biased far beyond its errors.
  EXPECT_EQ(nm.chosen, "ar");
  EXPECT_EQ(r.noise_ar, nm.ar);
  const auto est = ToArray(r.params), tru = ToArray(truth);
  const ParamLayout lay(motion);
  for (int p : lay.free())
    EXPECT_LE(std::abs(est[p] - tru[p]), kSeTol * r.std_errors[p]) << kParamNames[p] << " " << est[p];
  EXPECT_GT(nm.alternative->vaf_unclipped.total, r.vaf_unclipped.total);
  EXPECT_GT(std::abs(oe_fit.K_v - truth.K_v), kSeTol * nm.alternative->std_errors[kKv]);
  EXPECT_TRUE(nm.alternative->noise_ar.empty());

  // Both are in the JSON.
  const std::string j = ToJson(r);
  EXPECT_NE(j.find("\"unit_root\": true"), std::string::npos);
  EXPECT_NE(j.find("\"alternative\": {\"noise_model\": \"output_error\""), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Seeds, SlowRemnant,
                         ::testing::Values(Case{"no-motion", 1}, Case{"no-motion", 2}, Case{"k1-w0.5", 1},
                                           Case{"k1-w0.5", 2}),
                         [](const auto& info) {
                           std::string s = std::string(info.param.condition) + "_" + std::to_string(info.param.seed);
                           for (char& ch : s)
                             if (ch == '-' || ch == '.') ch = '_';
                           return s;
                         });

// The seed's remnant (T_n = 0.2 s, pole 0.951): no unit root, no second fit.
TEST(UnitRoot, SeedRemnantIsNotNearAUnitRoot) {
  pilot::PilotParams p = test::TruePilot("k1-w0.5");
  p.remnant.K_n = test::RemnantGain80("k1-w0.5");
  const Result r = Identify({test::SimulateRun(test::Config(), "k1-w0.5", p, 0.01, 1, 3, true)}, {});
  EXPECT_FALSE(r.noise_model.unit_root);
  EXPECT_LT(r.noise_model.largest_root, r.noise_model.unit_root_threshold);
  EXPECT_EQ(r.noise_model.chosen, "ar");
  EXPECT_FALSE(r.noise_model.alternative.has_value());
}

TEST(UnitRoot, LargestArRootOfKnownPolynomials) {
  EXPECT_EQ(LargestArRoot({}), 0.0);
  EXPECT_EQ(LargestArRoot({-0.97}), 0.97);
  // (z - 0.9)(z - 0.5) = z^2 - 1.4 z + 0.45: a_1 = 1.4, a_2 = -0.45.
  EXPECT_NEAR(LargestArRoot({1.4, -0.45}), 0.9, 1e-12);
  // z^2 + 0.81: roots +-0.9 i.
  EXPECT_NEAR(LargestArRoot({0.0, -0.81}), 0.9, 1e-12);
}

}  // namespace
}  // namespace cybercue::ident
