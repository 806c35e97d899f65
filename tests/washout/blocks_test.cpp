// Washout blocks against analytic solutions.
#include "cybercue/washout/blocks.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cybercue::washout {
namespace {

constexpr double kDt = 0.01;
// A step held constant between samples is reproduced exactly by the
// first-order-hold discretisation; only rounding remains.
constexpr double kExactTol = 1e-12;
// A sine is not linear between samples: FOH error is O((w dt)^2).
constexpr double kSineTol = 2e-4;

TEST(HighPassTest, FirstOrderStepIsExponential) {
  HighPass hp({1, 0.5, 1.0, 0.0, 0.7}, kDt);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kDt;
    EXPECT_NEAR(hp.Step(1.0), 0.7 * std::exp(-0.5 * t), kExactTol) << "k=" << k;
  }
}

TEST(HighPassTest, SecondOrderCriticallyDampedStep) {
  // s^2/(s+w)^2 of a unit step: (1 - w t) e^{-w t}.
  const double w = 2.5;
  HighPass hp({2, w, 1.0, 0.0, 1.0}, kDt);
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kDt;
    EXPECT_NEAR(hp.Step(1.0), (1.0 - w * t) * std::exp(-w * t), kExactTol) << "k=" << k;
  }
}

TEST(HighPassTest, ThirdOrderStepByPartialFractions) {
  // s^3/((s+w)^2 (s+b)) step -> s^2/((s+w)^2 (s+b)):
  //   A/(s+b) + B/(s+w) + C/(s+w)^2 with A = b^2/(w-b)^2, B = 1 - A,
  //   C = w^2/(b-w) (residue at the double pole).
  const double w = 2.5, b = 0.25;
  const double A = b * b / ((w - b) * (w - b));
  const double B = 1.0 - A;
  const double C = w * w / (b - w);
  HighPass hp({3, w, 1.0, b, 1.0}, kDt);
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    const double y = A * std::exp(-b * t) + (B + C * t) * std::exp(-w * t);
    EXPECT_NEAR(hp.Step(1.0), y, 1e-11) << "k=" << k;
  }
}

// Steady-state gain and phase of a block driven by sin(w t), fitted by least
// squares over whole periods after the transient.
std::complex<double> MeasuredResponse(auto& block, double w, double dt) {
  const double period = 2.0 * std::numbers::pi / w;
  const int settle = static_cast<int>(std::ceil(40.0 / dt));
  const int n = static_cast<int>(std::llround(8 * period / dt));
  double ss = 0, sc = 0, ys = 0, yc = 0, cs = 0;
  for (int k = 0; k < settle + n; ++k) {
    const double t = k * dt;
    const double y = block.Step(std::sin(w * t));
    if (k >= settle) {
      const double s = std::sin(w * t), c = std::cos(w * t);
      ss += s * s;
      sc += c * c;
      cs += s * c;
      ys += y * s;
      yc += y * c;
    }
  }
  // Solve [ss cs; cs sc] [a; b] = [ys; yc], y = a sin + b cos = Im((a + j b) e^{jwt}).
  const double det = ss * sc - cs * cs;
  const double a = (ys * sc - yc * cs) / det;
  const double bb = (yc * ss - ys * cs) / det;
  return {a, bb};
}

TEST(HighPassTest, FrequencyResponseMatchesAnalytic) {
  const double w0 = 2.0, zeta = 0.7, wb = 0.3;
  for (double w : {0.3, 1.0, 3.0, 10.0}) {
    const std::complex<double> s(0.0, w);
    const auto analytic = s * s * s / ((s * s + 2.0 * zeta * w0 * s + w0 * w0) * (s + wb));
    HighPass hp({3, w0, zeta, wb, 1.0}, 0.001);
    const auto measured = MeasuredResponse(hp, w, 0.001);
    EXPECT_NEAR(std::abs(measured - analytic), 0.0, kSineTol * std::abs(analytic) + 1e-6) << "w=" << w;
  }
}

TEST(LowPassTest, StepResponses) {
  const double w = 5.0;
  LowPass lp1({1, w, 1.0, 2.0}, kDt);
  LowPass lp2({2, w, 1.0, 1.0}, kDt);
  for (int k = 0; k < 500; ++k) {
    const double t = k * kDt;
    EXPECT_NEAR(lp1.Step(1.0), 2.0 * (1.0 - std::exp(-w * t)), kExactTol);
    EXPECT_NEAR(lp2.Step(1.0), 1.0 - (1.0 + w * t) * std::exp(-w * t), kExactTol);
  }
}

TEST(LowPassTest, FrequencyResponseMatchesAnalytic) {
  const double w0 = 5.0, zeta = 0.5;
  for (double w : {0.5, 5.0, 20.0}) {
    const std::complex<double> s(0.0, w);
    const auto analytic = w0 * w0 / (s * s + 2.0 * zeta * w0 * s + w0 * w0);
    LowPass lp({2, w0, zeta, 1.0}, 0.001);
    EXPECT_NEAR(std::abs(MeasuredResponse(lp, w, 0.001) - analytic), 0.0, kSineTol) << "w=" << w;
  }
}

TEST(IntegratorTest, RampIntegratesExactly) {
  Integrator in(kDt);
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kDt;
    EXPECT_NEAR(in.Step(3.0 * t), 1.5 * t * t, 1e-11);
  }
}

TEST(RateLimitTest, StepBecomesRampAtTheRate) {
  const double rate = 3.0 * std::numbers::pi / 180.0;  // 3 deg/s
  RateLimit rl(rate, kDt);
  double prev = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double y = rl.Step(0.5);
    EXPECT_LE(std::abs(y - prev), rate * kDt * (1 + 1e-12));
    EXPECT_NEAR(y, std::min(0.5, (k + 1) * rate * kDt), 1e-12);
    prev = y;
  }
}

TEST(MagnitudeLimitTest, Clips) {
  MagnitudeLimit m(0.2);
  EXPECT_EQ(m.Step(0.1), 0.1);
  EXPECT_EQ(m.Step(0.3), 0.2);
  EXPECT_EQ(m.Step(-5.0), -0.2);
}

TEST(BlocksTest, ResetRestoresRest) {
  std::vector<Block> blocks{Gain(2.0),
                            HighPass({2, 1.0, 0.7, 0.0, 1.0}, kDt),
                            LowPass({1, 1.0, 1.0, 1.0}, kDt),
                            Integrator(kDt),
                            RateLimit(0.1, kDt),
                            MagnitudeLimit(0.3)};
  for (auto& b : blocks) {
    std::vector<double> first, second;
    for (int k = 0; k < 100; ++k) first.push_back(StepBlock(b, std::sin(0.1 * k)));
    ResetBlock(b);
    for (int k = 0; k < 100; ++k) second.push_back(StepBlock(b, std::sin(0.1 * k)));
    EXPECT_EQ(first, second);
  }
}

TEST(BlocksTest, BadParametersThrow) {
  EXPECT_THROW(HighPass({4, 1.0, 1.0, 0.0, 1.0}, kDt), std::invalid_argument);
  EXPECT_THROW(HighPass({1, 0.0, 1.0, 0.0, 1.0}, kDt), std::invalid_argument);
  EXPECT_THROW(HighPass({3, 1.0, 1.0, 0.0, 1.0}, kDt), std::invalid_argument);  // omega_b
  EXPECT_THROW(HighPass({2, 1.0, -1.0, 0.0, 1.0}, kDt), std::invalid_argument);
  EXPECT_THROW(LowPass({3, 1.0, 1.0, 1.0}, kDt), std::invalid_argument);
  EXPECT_THROW(RateLimit(0.0, kDt), std::invalid_argument);
  EXPECT_THROW(MagnitudeLimit(-1.0), std::invalid_argument);
  EXPECT_THROW(Integrator(0.0), std::invalid_argument);
  EXPECT_THROW(Gain(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace cybercue::washout
