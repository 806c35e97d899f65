// Statistics of stats.json against tabulated values, closed forms and a
// textbook repeated-measures ANOVA.
#include "cybercue/experiment/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace cybercue::experiment {
namespace {

TEST(IncompleteBeta, ClosedForms) {
  // I_x(a, 1) = x^a, I_x(1, b) = 1 - (1 - x)^b, I_x(a, a) at x = 1/2 is 1/2.
  EXPECT_NEAR(RegularizedIncompleteBeta(2.5, 1.0, 0.3), std::pow(0.3, 2.5), 1e-13);
  EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 3.5, 0.6), 1.0 - std::pow(0.4, 3.5), 1e-13);
  EXPECT_NEAR(RegularizedIncompleteBeta(7.0, 7.0, 0.5), 0.5, 1e-13);
  EXPECT_EQ(RegularizedIncompleteBeta(2.0, 3.0, 0.0), 0.0);
  EXPECT_EQ(RegularizedIncompleteBeta(2.0, 3.0, 1.0), 1.0);
  EXPECT_TRUE(std::isnan(RegularizedIncompleteBeta(-1.0, 3.0, 0.5)));
}

TEST(StudentT, CdfClosedForms) {
  for (double t : {-4.0, -1.3, 0.0, 0.7, 2.5, 9.0}) {
    EXPECT_NEAR(StudentTCdf(t, 1), 0.5 + std::atan(t) / std::numbers::pi, 1e-13) << t;
    EXPECT_NEAR(StudentTCdf(t, 2), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-13) << t;
    const double x = t / std::sqrt(4.0 + t * t);
    EXPECT_NEAR(StudentTCdf(t, 4), 0.5 + 0.75 * x * (1.0 - x * x / 3.0), 1e-13) << t;
  }
}

TEST(StudentT, QuantilesMatchTables) {
  // Two-sided 95% and 99% critical values (e.g. NIST/SEMATECH e-Handbook,
  // table 1.3.6.7.2), to the 3-4 decimals tabulated.
  struct Row {
    double p, df, t;
  };
  const Row rows[] = {{0.975, 1, 12.7062}, {0.975, 2, 4.3027},  {0.975, 3, 3.1824},  {0.975, 4, 2.7764},
                      {0.975, 5, 2.5706},  {0.975, 10, 2.2281}, {0.975, 30, 2.0423}, {0.995, 5, 4.0321},
                      {0.95, 5, 2.0150},   {0.95, 30, 1.6973},  {0.975, 100, 1.9840}};
  for (const auto& r : rows) EXPECT_NEAR(StudentTQuantile(r.p, r.df), r.t, 5e-5) << r.p << " " << r.df;
  EXPECT_NEAR(StudentTQuantile(0.025, 5), -2.5706, 5e-5);
  EXPECT_EQ(StudentTQuantile(0.5, 7), 0.0);
  // Inverse of the cdf to rounding.
  for (double df : {1.0, 2.5, 5.0, 40.0})
    for (double p : {0.6, 0.9, 0.999}) EXPECT_NEAR(StudentTCdf(StudentTQuantile(p, df), df), p, 1e-12);
}

TEST(FDistribution, CriticalValuesMatchTables) {
  // Upper 5% and 1% points of F (NIST/SEMATECH table 1.3.6.7.3).
  EXPECT_NEAR(FSurvival(3.287, 3, 15), 0.05, 2e-4);
  EXPECT_NEAR(FSurvival(4.103, 2, 10), 0.05, 2e-4);
  EXPECT_NEAR(FSurvival(3.072, 3, 21), 0.05, 2e-4);
  EXPECT_NEAR(FSurvival(4.874, 3, 21), 0.01, 1e-4);
  EXPECT_NEAR(FSurvival(6.608, 1, 5), 0.05, 2e-4);
  // F(1, n) = T(n)^2.
  EXPECT_NEAR(FSurvival(2.5706 * 2.5706, 1, 5), 0.05, 1e-5);
  EXPECT_EQ(FSurvival(0.0, 3, 15), 1.0);
}

TEST(MeanConfidence, HandWorked) {
  // x = 1..6: mean 3.5, sd = sqrt(3.5), half width t(0.975,5) sd/sqrt(6).
  const MeanCi m = MeanConfidence({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(m.n, 6);
  EXPECT_DOUBLE_EQ(m.mean, 3.5);
  EXPECT_NEAR(m.sd, std::sqrt(3.5), 1e-14);
  EXPECT_NEAR(m.half_width, 2.570582 * std::sqrt(3.5) / std::sqrt(6.0), 1e-5);
  EXPECT_NEAR(m.lo, 3.5 - m.half_width, 1e-14);
  // NaN entries are dropped; one value has no interval.
  const MeanCi one = MeanConfidence({NAN, 2.0, NAN});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 2.0);
  EXPECT_TRUE(std::isnan(one.hi));
  EXPECT_EQ(MeanConfidence({NAN}).n, 0);
}

TEST(RepeatedMeasuresAnova, FieldBushtuckerExample) {
  // Field, "Discovering Statistics Using SPSS" (3rd ed., 2009), section 13.4:
  // 8 celebrities x 4 animals, time to retch (s). Hand-worked there:
  // SS_M = 83.13, SS_R = 153.38, F(3, 21) = 3.79, p = .026 (sphericity assumed).
  const std::vector<std::vector<double>> y = {{8, 7, 1, 6}, {9, 5, 2, 5}, {6, 2, 3, 8},  {5, 3, 1, 9},
                                              {8, 4, 5, 8}, {7, 5, 6, 7}, {10, 2, 7, 2}, {12, 6, 8, 1}};
  const Anova a = RepeatedMeasuresAnova(y);
  EXPECT_EQ(a.subjects, 8);
  EXPECT_EQ(a.conditions, 4);
  EXPECT_DOUBLE_EQ(a.df1, 3);
  EXPECT_DOUBLE_EQ(a.df2, 21);
  EXPECT_NEAR(a.ss_conditions, 83.125, 1e-10);
  EXPECT_NEAR(a.ss_subjects, 17.375, 1e-10);
  EXPECT_NEAR(a.ss_error, 153.375, 1e-10);
  EXPECT_NEAR(a.F, 3.7938, 1e-4);
  EXPECT_NEAR(a.p, 0.026, 5e-4);
}

TEST(RepeatedMeasuresAnova, SubjectOffsetsDoNotMatter) {
  // Adding a constant per subject leaves F unchanged (it goes into SS_subjects).
  std::vector<std::vector<double>> y = {{1, 2, 4}, {2, 2.5, 5}, {0.5, 2, 3}, {1.5, 3, 4.5}};
  const Anova a = RepeatedMeasuresAnova(y);
  for (size_t i = 0; i < y.size(); ++i)
    for (double& v : y[i]) v += 10.0 * static_cast<double>(i);
  const Anova b = RepeatedMeasuresAnova(y);
  EXPECT_NEAR(a.F, b.F, 1e-9 * a.F);
  EXPECT_NEAR(a.p, b.p, 1e-12);
  EXPECT_THROW(RepeatedMeasuresAnova({{1, 2}}), std::invalid_argument);
  EXPECT_THROW(RepeatedMeasuresAnova({{1, NAN}, {2, 3}}), std::invalid_argument);
}

TEST(PairedT, HandWorked) {
  // d = a - b = -1, 0, -1, -1, -2: mean -1, sd sqrt(0.5), t = -1/(sqrt(0.5)/sqrt(5)) = -sqrt(10).
  const PairedT r = PairedTTest({1, 2, 3, 4, 5}, {2, 2, 4, 5, 7});
  EXPECT_EQ(r.n, 5);
  EXPECT_DOUBLE_EQ(r.mean_difference, -1.0);
  EXPECT_NEAR(r.t, -std::sqrt(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.df, 4);
  // Two-sided p from the df = 4 closed form of the cdf.
  const double x = std::sqrt(10.0) / std::sqrt(14.0);
  const double cdf = 0.5 + 0.75 * x * (1.0 - x * x / 3.0);
  EXPECT_NEAR(r.p, 2.0 * (1.0 - cdf), 1e-12);
  EXPECT_NEAR(Bonferroni(r.p, 6), 6.0 * r.p, 1e-15);
  EXPECT_EQ(Bonferroni(0.4, 6), 1.0);
  // Pairs with a NaN are dropped.
  EXPECT_EQ(PairedTTest({1, NAN, 3}, {2, 5, 1}).n, 2);
}

}  // namespace
}  // namespace cybercue::experiment
