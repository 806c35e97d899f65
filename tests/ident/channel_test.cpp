// Accuracy of the identifier's channel simulation (ident/channel.h) against
// the analytic steady-state response of a sinusoid, and against the
// real-time pilot's first-order hold (signal::SimulateDelayedLti).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "cybercue/ident/channel.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/signal/delayed_lti.h"

namespace cybercue::ident {
namespace {

// Max error over the last 20 s of y against A|H| sin(w t + arg H) (after transients),
// relative to A|H|.
double SteadyStateError(const std::vector<double>& y, std::complex<double> h, double w, double dt) {
  double err = 0.0;
  const size_t n = y.size();
  for (size_t k = n - 2000; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double exact = std::abs(h) * std::sin(w * t + std::arg(h));
    err = std::max(err, std::abs(y[k] - exact));
  }
  return err / std::abs(h);
}

std::vector<double> Sine(double w, double dt, size_t n) {
  std::vector<double> x(n);
  for (size_t k = 0; k < n; ++k) x[k] = std::sin(w * static_cast<double>(k) * dt);
  return x;
}

pilot::PilotParams Pilot() {
  pilot::PilotParams p;
  p.K_v = 1.8;
  p.T_L = 0.2;
  p.tau_v = 0.283;
  p.K_m = 2.0;
  p.tau_m = 0.1847;
  p.omega_nm = 10.0;
  p.zeta_nm = 0.25;
  return p;
}

// The highest forcing frequency (Table 1) at 100 Hz: the cubic hold is >= 50x
// more accurate than the FOH, and within 1e-4 of the analytic response.
TEST(Channel, MotionChannelAtHighestForcingFrequency) {
  const double dt = 0.01, w = 17.564;
  const auto p = Pilot();
  const auto x = Sine(w, dt, 9000);
  const auto h = pilot::Hpm(p, w);
  const double cubic = SteadyStateError(SimulateChannel(pilot::MotionTf(p), p.tau_m, dt, x), h, w, dt);
  const double foh = SteadyStateError(signal::SimulateDelayedLti(pilot::MotionTf(p), p.tau_m, dt, x), h, w, dt);
  RecordProperty("cubic_rel_error", std::to_string(cubic));
  RecordProperty("foh_rel_error", std::to_string(foh));
  EXPECT_LT(cubic, 1e-4);
  EXPECT_GT(foh, 50.0 * cubic);
}

TEST(Channel, VisualChannelAcrossForcingBand) {
  const double dt = 0.01;
  const auto p = Pilot();
  for (double w : {0.46, 2.071, 7.9, 14.88, 17.564}) {
    const auto x = Sine(w, dt, 9000);
    const double err = SteadyStateError(SimulateChannel(pilot::VisualTf(p), p.tau_v, dt, x), pilot::Hpv(p, w), w, dt);
    EXPECT_LT(err, 1e-4) << "omega " << w;
  }
}

TEST(Channel, FractionalDelayOfASine) {
  const double dt = 0.01, w = 10.0;
  const auto x = Sine(w, dt, 3000);
  for (double tau : {0.0, 0.004, 0.01, 0.2837}) {
    const auto y = DelaySamples(x, tau, dt);
    double err = 0.0;
    for (size_t k = 100; k < 2990; ++k)
      err = std::max(err, std::abs(y[k] - std::sin(w * (static_cast<double>(k) * dt - tau))));
    EXPECT_LT(err, 1e-4) << "tau " << tau;
  }
}

TEST(Channel, CubicHoldIsExactForCubicInput) {
  // Input a cubic polynomial of t: the reconstruction is exact, so the result
  // equals the continuous response (here of 1/(s+1), from rest at t = 0 with
  // x(0) = 0): compare with a 1 ms first-order hold as reference.
  const signal::TransferFunction tf{{1.0}, {1.0, 1.0}};
  const double dt = 0.05;
  std::vector<double> x(200), xf(2000);
  auto f = [](double t) { return 0.3 * t - 0.2 * t * t + 0.01 * t * t * t; };
  for (size_t k = 0; k < x.size(); ++k) x[k] = f(static_cast<double>(k) * dt);
  for (size_t k = 0; k < xf.size(); ++k) xf[k] = f(static_cast<double>(k) * dt / 10.0);
  const auto y = FilterCubicHold(tf, dt, x);
  const auto yf = FilterCubicHold(tf, dt / 10.0, xf);
  for (size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(y[k], yf[10 * k], 1e-9 * (1.0 + std::abs(yf[10 * k])));
}

}  // namespace
}  // namespace cybercue::ident
