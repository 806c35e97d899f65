// The identifier's quality flags (ident/quality.h): each flag against a case
// built by hand, BOBYQA's own behaviour near a bound (the mechanism the
// near-bound band is for), and Identify() on a good fit, on a fit whose truth
// lies outside the bounds and on a "pilot" that is noise.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cybercue/ident/identifier.h"
#include "cybercue/ident/quality.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/ident/stages.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A multimodal fit well inside the default bounds, every SE finite, 80 % VAF.
QualityInputs Clean() {
  QualityInputs in;
  in.layout = ParamLayout::Multimodal();
  const Bounds b;
  in.lo = b.lo;
  in.hi = b.hi;
  in.value = ToArray(test::TruePilot("k1-w0.5"));
  for (int i = 0; i < kNumParams; ++i) {
    in.first_step[i] = 0.01 * (b.hi[i] - b.lo[i]);
    in.std_error[i] = 0.01;
  }
  in.vaf_total_unclipped = 80.0;
  return in;
}

TEST(Quality, CleanFitIsNotFlagged) {
  const Quality q = AssessQuality(Clean());
  EXPECT_FALSE(q.flagged());
  EXPECT_TRUE(q.Reasons().empty());
  EXPECT_EQ(q.min_vaf, kDefaultMinVafPercent);
}

struct BoundCase {
  const char* name;
  double offset_in_steps;  // value = bound + offset * first_step (inward)
  bool from_hi;
  bool at, near;
};

void PrintTo(const BoundCase& c, std::ostream* os) { *os << c.name; }

class QualityBound : public ::testing::TestWithParam<BoundCase> {};

TEST_P(QualityBound, FlagsAtAndNearABound) {
  const BoundCase& c = GetParam();
  QualityInputs in = Clean();
  const double step = in.first_step[kTL];
  in.value[kTL] = c.from_hi ? in.hi[kTL] - c.offset_in_steps * step : in.lo[kTL] + c.offset_in_steps * step;
  const Quality q = AssessQuality(in);
  EXPECT_EQ(q.at_bound == std::vector<std::string>{"T_L"}, c.at) << c.name;
  EXPECT_EQ(q.near_bound == std::vector<std::string>{"T_L"}, c.near) << c.name;
  EXPECT_EQ(q.flagged(), c.at || c.near);
  if (c.at) EXPECT_TRUE(q.near_bound.empty());  // at a bound is not also "near" it
}

INSTANTIATE_TEST_SUITE_P(
    Cases, QualityBound,
    ::testing::Values(BoundCase{"OnLo", 0.0, false, true, false}, BoundCase{"OnHi", 0.0, true, true, false},
                      BoundCase{"LoPlusOneStep", 1.0, false, false, true},  // where BOBYQA parks a start
                      BoundCase{"HiMinusHalfStep", 0.5, true, false, true},
                      BoundCase{"LoPlusOneAndAHalfSteps", 1.5, false, false, false},
                      BoundCase{"HiMinusTwoSteps", 2.0, true, false, false}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Quality, NonFiniteStandardErrorsOfFreeParametersOnly) {
  QualityInputs in = Clean();
  in.std_error[kTauV] = kNaN;
  in.std_error[kZetaNm] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(AssessQuality(in).nonfinite_se, (std::vector<std::string>{"tau_v", "zeta_nm"}));
  // The visual model fixes K_m = tau_m = 0 (at their lower bounds), with NaN
  // standard errors: not estimated, so not flagged.
  QualityInputs v = Clean();
  v.layout = ParamLayout::Visual();
  v.value[kKm] = v.value[kTauM] = 0.0;
  v.std_error[kKm] = v.std_error[kTauM] = kNaN;
  EXPECT_FALSE(AssessQuality(v).flagged());
}

TEST(Quality, LowVafBelowTheThresholdOnly) {
  QualityInputs in = Clean();
  in.vaf_total_unclipped = 49.99;
  EXPECT_TRUE(AssessQuality(in).low_vaf);
  in.vaf_total_unclipped = 50.0;
  EXPECT_FALSE(AssessQuality(in).low_vaf);
  in.vaf_total_unclipped = -493.0;  // unclipped: a model worse than none
  EXPECT_TRUE(AssessQuality(in).low_vaf);
  in.vaf_total_unclipped = kNaN;
  EXPECT_TRUE(AssessQuality(in).low_vaf);
  in.vaf_total_unclipped = 70.0;
  in.min_vaf = 75.0;
  const Quality q = AssessQuality(in);
  EXPECT_TRUE(q.low_vaf);
  EXPECT_EQ(q.min_vaf, 75.0);
  ASSERT_EQ(q.Reasons().size(), 1u);
  EXPECT_EQ(q.Reasons()[0], "total VAF below 75 %");
}

TEST(Quality, OneReasonPerFlag) {
  Quality q;
  q.at_bound = {"K_m"};
  q.near_bound = {"K_v", "T_L"};
  q.nonfinite_se = {"tau_m"};
  q.low_vaf = true;
  EXPECT_TRUE(q.flagged());
  EXPECT_EQ(q.Reasons(), (std::vector<std::string>{"K_m at a bound", "K_v within one first polish step of a bound",
                                                   "T_L within one first polish step of a bound",
                                                   "standard error of tau_m not finite", "total VAF below 50 %"}));
}

// The mechanism behind near_bound, from BOBYQA itself: a start closer to a
// bound than the initial step is moved to bound + step; on a cost that gives
// the polish nothing to improve (flat) the result stays there, and the flags
// call it near the bound.
TEST(Quality, BobyqaParksAStartNearABoundOneStepInside) {
  constexpr double kLo = 0.001, kHi = 20.0, kStep = 0.01 * (kHi - kLo);
  const Objective flat = [](const std::vector<double>&) { return 1.0; };
  const auto x = Polish(flat, {{kLo}, {kHi}}, {0.05}, {kStep}, 200);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_NEAR(x[0], kLo + kStep, 1e-12);
  QualityInputs in = Clean();
  in.lo[kKv] = kLo;
  in.hi[kKv] = kHi;
  in.first_step[kKv] = kStep;
  in.value[kKv] = x[0];
  const Quality q = AssessQuality(in);
  EXPECT_EQ(q.near_bound, std::vector<std::string>{"K_v"});
  EXPECT_TRUE(q.at_bound.empty());
}

// Identify(): flags from the fit itself.
TEST(QualityOfIdentify, GoodFitIsNotFlagged) {
  const auto cfg = test::Config();
  const Data d = PrepareData({test::SimulateRun(cfg, "k1-w0.5", test::TruePilot("k1-w0.5"), 0.01, 1, 3, false)}, {});
  const Result r = Identify(d, {});
  EXPECT_FALSE(r.quality.flagged()) << (r.quality.Reasons().empty() ? "" : r.quality.Reasons()[0]);
  EXPECT_EQ(r.quality.at_bound, r.at_bound);
}

TEST(QualityOfIdentify, TruthBeyondABoundIsAtTheBound) {
  const auto cfg = test::Config();
  const Data d = PrepareData({test::SimulateRun(cfg, "k1-w0.5", test::TruePilot("k1-w0.5"), 0.01, 1, 3, false)}, {});
  Options o;
  o.bounds.hi[kKv] = 1.5;  // the true K_v is 1.8
  const Result r = Identify(d, o);
  EXPECT_EQ(r.quality.at_bound, r.at_bound);
  EXPECT_NE(std::find(r.at_bound.begin(), r.at_bound.end(), "K_v"), r.at_bound.end());
  EXPECT_TRUE(r.quality.flagged());
}

TEST(QualityOfIdentify, NoisePilotIsLowVaf) {
  const auto cfg = test::Config();
  RunSignals run = test::SimulateRun(cfg, "k1-w0.5", test::TruePilot("k1-w0.5"), 0.01, 1, 3, false);
  pilot::GaussianNoise g(7);
  for (double& v : run.u) v = 0.01 * g.Next();  // u unrelated to e and phi_w
  const Result r = Identify(PrepareData({run}, {}), {});
  EXPECT_LT(r.vaf_unclipped.total, kDefaultMinVafPercent);
  EXPECT_TRUE(r.quality.low_vaf);
  EXPECT_TRUE(r.quality.flagged());
  // The flags travel in the JSON and the strict reader gives them back.
  const ResultFile f = ParseResultText(ToJson(r), "r.json");
  ASSERT_TRUE(f.quality.has_value());
  EXPECT_EQ(f.quality->at_bound, r.quality.at_bound);
  EXPECT_EQ(f.quality->near_bound, r.quality.near_bound);
  EXPECT_EQ(f.quality->nonfinite_se, r.quality.nonfinite_se);
  EXPECT_TRUE(f.quality->low_vaf);
}

}  // namespace
}  // namespace cybercue::ident
