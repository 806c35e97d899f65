// Schroeder criterion: analytic gain/phase of Eq. (1) at 1 rad/s and the
// seed's published classification (Fig. 6).
#include "cybercue/fidelity/schroeder.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cybercue/config/criterion_file.h"
#include "cybercue/config/task_config.h"

namespace cybercue::fidelity {
namespace {

constexpr double kPublishedTol = 5e-4;  // the specification quotes 0.894 and 26.57 deg

SchroederCriterion Shipped() {
  return config::LoadSchroederCriterion(std::string(CYBERCUE_CONFIG_DIR) + "/criteria/schroeder-roll.yaml");
}

TEST(Schroeder, PublishedPointForK1W05) {
  const auto p = Evaluate(Shipped(), {"k1-w0.5", 1.0, 0.5});
  EXPECT_NEAR(p.gain, 0.894, kPublishedTol);
  EXPECT_NEAR(p.phase_deg, 26.57, 5e-3);
}

TEST(Schroeder, MatchesFrequencyResponseOfWashout) {
  // Independent route: evaluate Hw(j) through the transfer function.
  for (const auto& c : std::vector<washout::Condition>{{"a", 0.7, 0.3}, {"b", 0.5, 2.0}, {"c", 1.0, 0.1}}) {
    const auto h = signal::FrequencyResponse(washout::RollWashoutTf(c), 1.0);
    const auto p = Evaluate(Shipped(), c);
    EXPECT_NEAR(p.gain, std::abs(h), 1e-12);
    EXPECT_NEAR(p.phase_deg, std::arg(h) * 180 / M_PI, 1e-9);
  }
}

TEST(Schroeder, SeedConditionsFallInFig6Regions) {
  const auto cfg = config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  const auto crit = config::LoadSchroederCriterion(cfg.criterion_file);
  std::map<std::string, std::string> expect{
      {"one-to-one", "high"}, {"k1-w0.5", "high"}, {"k0.5-w0.5", "medium"}, {"no-motion", "low"}};
  ASSERT_EQ(cfg.conditions.size(), 4u);
  for (const auto& c : cfg.conditions) EXPECT_EQ(Evaluate(crit, c).region, expect[c.name]) << c.name;
}

TEST(Schroeder, PointInPolygon) {
  const std::vector<std::pair<double, double>> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(InsidePolygon(sq, 0.5, 0.5));
  EXPECT_TRUE(InsidePolygon(sq, 1.0, 0.5));  // boundary counts as inside
  EXPECT_FALSE(InsidePolygon(sq, 1.5, 0.5));
  EXPECT_FALSE(InsidePolygon(sq, -0.1, 0.0));
}

}  // namespace
}  // namespace cybercue::fidelity
