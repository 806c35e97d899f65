// LTI utilities against analytic results.
#include "cybercue/signal/lti.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "cybercue/signal/delayed_lti.h"
#include "cybercue/signal/lti_filter.h"

namespace cybercue::signal {
namespace {

constexpr double kTol = 1e-12;

TEST(TransferFunction, RealizationReproducesFrequencyResponse) {
  // Eq. (2) of the seed.
  const TransferFunction tf{{4.627, 4.627 * 2.038}, {1, 4.646, 7.937, 0}};
  const StateSpace ss = Realize(tf);
  ASSERT_EQ(ss.order(), 3);
  for (double w : {0.1, 0.5, 1.0, 3.0, 10.0, 30.0}) {
    const std::complex<double> s(0, w);
    const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(3, 3) - ss.A.cast<std::complex<double>>();
    const std::complex<double> h_ss =
        (ss.C.cast<std::complex<double>>() * M.inverse() * ss.B.cast<std::complex<double>>())(0, 0) + ss.D(0, 0);
    // Analytic value of the factored form.
    const std::complex<double> h = 4.627 * (s + 2.038) / (s * (s * s + 4.646 * s + 7.937));
    EXPECT_NEAR(std::abs(h_ss - h) / std::abs(h), 0.0, kTol) << "w=" << w;
    EXPECT_NEAR(std::abs(FrequencyResponse(tf, w) - h) / std::abs(h), 0.0, kTol);
  }
}

TEST(TransferFunction, BiproperHasFeedthrough) {
  const TransferFunction tf{{2, 3}, {1, 5}};  // 2 + (3-10)/(s+5)
  const StateSpace ss = Realize(tf);
  EXPECT_DOUBLE_EQ(ss.D(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(ss.A(0, 0), -5.0);
  EXPECT_DOUBLE_EQ(ss.B(0, 0) * ss.C(0, 0), -7.0);
}

TEST(TransferFunction, RejectsImproperAndNonFinite) {
  EXPECT_THROW(ValidateTransferFunction({{1, 0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(ValidateTransferFunction({{1}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(ValidateTransferFunction({{NAN}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(ValidateTransferFunction({{1}, {}}), std::invalid_argument);
  EXPECT_NO_THROW(ValidateTransferFunction({{0, 1}, {1, 1}}));  // leading zero numerator is fine
}

TEST(Discretization, ZohOfFirstOrderMatchesAnalytic) {
  // x' = -a x + b u:  Phi = e^{-a dt}, Gamma = b (1 - e^{-a dt}) / a.
  const double a = 2.5, b = 1.7, dt = 0.01;
  const auto d = DiscretizeZoh(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, b), dt);
  EXPECT_NEAR(d.Phi(0, 0), std::exp(-a * dt), kTol);
  EXPECT_NEAR(d.Gamma(0, 0), b * (1 - std::exp(-a * dt)) / a, kTol);
}

TEST(Discretization, FohIsExactForRampInput) {
  // H = 1/(s+a) driven by u = t from rest: y = t/a - (1 - e^{-a t})/a^2.
  const double a = 3.0, dt = 0.01;
  LtiFilter f({{1.0}, {1.0, a}}, dt);
  double y = 0;
  for (int k = 0; k <= 500; ++k) y = f.Step(k * dt);
  const double t = 500 * dt;
  EXPECT_NEAR(y, t / a - (1 - std::exp(-a * t)) / (a * a), 1e-12);
}

TEST(Discretization, FilterWithoutDynamicsIsAGain) {
  LtiFilter f({{0.5}, {1.0}}, 0.01);
  EXPECT_EQ(f.Step(2.0), 1.0);
  EXPECT_EQ(f.order(), 0);
}

class FractionalDelayTest : public ::testing::TestWithParam<double> {};

TEST_P(FractionalDelayTest, SineIsDelayedByTau) {
  // Steady-state sine through a pure delay: output equals sin(w (t - tau)).
  const double tau = GetParam(), dt = 0.01;
  constexpr double kSineTol = 2e-5;  // cubic interpolation error, (w dt)^4 / 24 scale at w = 5
  FractionalDelay d(tau, dt);
  double max_err = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    const double y = d.Step(std::sin(5.0 * t));
    if (t > tau + 0.05) max_err = std::max(max_err, std::abs(y - std::sin(5.0 * (t - tau))));
  }
  EXPECT_LT(max_err, kSineTol) << "tau=" << tau;
}

INSTANTIATE_TEST_SUITE_P(Delays, FractionalDelayTest, ::testing::Values(0.0, 0.004, 0.01, 0.0137, 0.18, 0.283, 0.5));

TEST(DelayedLti, SteadyStateMatchesFrequencyResponseWithDelay) {
  const TransferFunction tf{{100.0}, {1.0, 5.0, 100.0}};  // neuromuscular-like
  const double tau = 0.2837, dt = 0.01, w = 2.0;
  const auto h = FrequencyResponse(tf, w) * std::exp(std::complex<double>(0, -w * tau));
  DelayedLti ch(tf, tau, dt);
  double max_err = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const double y = ch.Step(std::sin(w * t));
    if (t > 20) max_err = std::max(max_err, std::abs(y - std::abs(h) * std::sin(w * t + std::arg(h))));
  }
  EXPECT_LT(max_err, 1e-4 * std::abs(h));
}

}  // namespace
}  // namespace cybercue::signal
