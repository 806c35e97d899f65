// CentralDifference against derivatives known in closed form: exact for a
// quadratic inside and for a line everywhere, second-order accurate on a sine.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cybercue/signal/difference.h"

namespace cybercue::signal {
namespace {

constexpr double kTol = 1e-9;  // round-off of values of order 1e2

TEST(CentralDifference, ExactForAQuadraticInsideAndALineEverywhere) {
  constexpr double kDt = 0.01;
  std::vector<double> quad, line;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kDt;
    quad.push_back(3.0 * t * t - 2.0 * t + 1.0);  // derivative 6t - 2
    line.push_back(-4.0 * t + 7.0);               // derivative -4
  }
  const std::vector<double> dq = CentralDifference(quad, kDt), dl = CentralDifference(line, kDt);
  ASSERT_EQ(dq.size(), quad.size());
  for (size_t k = 1; k + 1 < quad.size(); ++k) EXPECT_NEAR(dq[k], 6.0 * k * kDt - 2.0, kTol) << k;
  for (size_t k = 0; k < line.size(); ++k) EXPECT_NEAR(dl[k], -4.0, kTol) << k;
  // One-sided at the ends: the forward and backward difference of the quadratic.
  EXPECT_NEAR(dq[0], (quad[1] - quad[0]) / kDt, kTol);
  EXPECT_NEAR(dq.back(), (quad.back() - quad[quad.size() - 2]) / kDt, kTol);
}

TEST(CentralDifference, ErrorOfASineShrinksWithTheSquareOfTheStep) {
  auto max_error = [](double dt) {
    std::vector<double> x;
    for (int k = 0; k * dt < 2.0; ++k) x.push_back(std::sin(3.0 * k * dt));
    const std::vector<double> d = CentralDifference(x, dt);
    double e = 0.0;
    for (size_t k = 1; k + 1 < x.size(); ++k) e = std::max(e, std::abs(d[k] - 3.0 * std::cos(3.0 * k * dt)));
    return e;
  };
  const double ratio = max_error(0.02) / max_error(0.01);
  EXPECT_NEAR(ratio, 4.0, 0.1);  // second order: halving the step quarters the error
}

TEST(CentralDifference, FewerThanTwoSamplesGiveZeros) {
  EXPECT_TRUE(CentralDifference({}, 0.01).empty());
  EXPECT_EQ(CentralDifference({5.0}, 0.01), std::vector<double>{0.0});
}

}  // namespace
}  // namespace cybercue::signal
