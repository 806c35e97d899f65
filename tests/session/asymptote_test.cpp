// The training stop rule: (max - min)/mean * 100 < change_pct over the last
// L scores, after at least min_runs, at most max_runs.
#include <gtest/gtest.h>

#include <cmath>

#include "cybercue/session/asymptote.h"

namespace cybercue::session {
namespace {

constexpr double kTol = 1e-12;

TEST(Asymptote, SpreadIsRangeOverMeanOfTheLastScores) {
  // last 3 of {2, 1.0, 1.1, 0.9}: range 0.2, mean 1.0 -> 20 %.
  EXPECT_NEAR(SpreadPct({2.0, 1.0, 1.1, 0.9}, 3), 20.0, kTol);
  // The early 2.0 is outside the window; with 4 it is inside: range 1.1, mean 1.25.
  EXPECT_NEAR(SpreadPct({2.0, 1.0, 1.1, 0.9}, 4), 1.1 / 1.25 * 100.0, kTol);
  EXPECT_TRUE(std::isnan(SpreadPct({1.0, 1.0}, 3)));  // not enough scores
  EXPECT_TRUE(std::isnan(SpreadPct({0.0, 0.0}, 2)));  // mean zero: undefined
}

TEST(Asymptote, RuleIsStrictlyBelowTheThreshold) {
  const std::vector<double> s = {1.0, 1.05};  // range 0.05, mean 1.025 -> 4.878 %
  EXPECT_TRUE(AsymptoteReached(s, 2, 4.9));
  EXPECT_FALSE(AsymptoteReached(s, 2, 0.05 / 1.025 * 100.0));  // equal is not below
  EXPECT_FALSE(AsymptoteReached(s, 3, 50.0));
}

TEST(Asymptote, TrainingStopsBetweenMinAndMax) {
  const TrainingRule r{5, 8, 3, 5.0};
  // Flat from the start: stops at min_runs, not before.
  std::vector<double> flat;
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(TrainingDone(flat, r), i >= 5) << i;
    flat.push_back(1.0);
  }
  // A learning curve 2.0, 1.6, 1.3, 1.1, 1.0, 0.99, 0.98: the last three are
  // within 5 % only from run 6 on (1.1,1.0,0.99 spread 10.7 %; 1.0,0.99,0.98 2.0 %).
  std::vector<double> learn = {2.0, 1.6, 1.3, 1.1, 1.0};
  EXPECT_FALSE(TrainingDone(learn, r));
  learn.push_back(0.99);
  EXPECT_FALSE(TrainingDone(learn, r));
  learn.push_back(0.98);
  EXPECT_TRUE(TrainingDone(learn, r));
  // Never converging: max_runs ends it.
  const std::vector<double> noisy = {1, 2, 1, 2, 1, 2, 1, 2};
  EXPECT_FALSE(TrainingDone({1, 2, 1, 2, 1, 2, 1}, r));
  EXPECT_TRUE(TrainingDone(noisy, r));
}

}  // namespace
}  // namespace cybercue::session
