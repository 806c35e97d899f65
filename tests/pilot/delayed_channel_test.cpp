// The pilot's delayed channels against the analytic frequency response: a
// sine through DelayedLti(H, tau, dt) settles to |H(jw)| sin(w t + arg H(jw)
// - w tau). Fractional delays (not multiples of dt) must be exact to < 1 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "cybercue/pilot/pilot_model.h"
#include "cybercue/signal/delayed_lti.h"

namespace cybercue::pilot {
namespace {

constexpr double kDt = 0.01;
constexpr double kDelayTol = 1e-3;       // s: the required "exact to 1 ms or better"
constexpr double kDelayTolTight = 1e-4;  // s: what cubic interpolation actually achieves here
// Gain: H(s) is discretised for an input linear between samples (FOH), and
// the linear interpolant of a sine has gain sinc^2(w dt/2) ~ 1 - (w dt)^2/12
// (8.3e-4 at 10 rad/s, 2.6e-3 at 17.56 rad/s, the highest Table 1 line).
// Against that analytic factor the remaining error (cubic delay
// interpolation, ~ (w dt)^4/24, and aliasing) must be tiny:
constexpr double kGainTol = 2e-4;
// and the raw gain loss stays within the FOH bound plus that:
double FohGain(double w) {
  const double x = 0.5 * w * kDt;
  return std::pow(std::sin(x) / x, 2);
}

struct Fit {
  double gain, phase;  // of y relative to sin(w t)
};

// Steady-state fit of y over whole periods after `settle` seconds.
Fit SineResponse(const signal::TransferFunction& tf, double tau, double w) {
  signal::DelayedLti ch(tf, tau, kDt);
  const double period = 2.0 * std::numbers::pi / w;
  const double settle = 40.0;
  const int periods = static_cast<int>(std::ceil(20.0 / period));
  // Integrate over exactly `periods` periods: choose N so N dt ~ periods*period.
  const long n_settle = std::lround(settle / kDt);
  const long n_fit = std::lround(periods * period / kDt);
  double s = 0, c = 0, ss = 0, cc = 0, sc = 0;
  for (long k = 0; k < n_settle + n_fit; ++k) {
    const double t = k * kDt;
    const double y = ch.Step(std::sin(w * t));
    if (k < n_settle) continue;
    const double sk = std::sin(w * t), ck = std::cos(w * t);
    s += y * sk;
    c += y * ck;
    ss += sk * sk;
    cc += ck * ck;
    sc += sk * ck;
  }
  // Least squares y = A sin + B cos.
  const double det = ss * cc - sc * sc;
  const double A = (s * cc - c * sc) / det, B = (c * ss - s * sc) / det;
  return {std::hypot(A, B), std::atan2(B, A)};
}

double WrapPi(double x) { return std::remainder(x, 2.0 * std::numbers::pi); }

struct Case {
  const char* name;
  double tau;
  double w;
  bool motion;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class DelayedChannel : public ::testing::TestWithParam<Case> {};

TEST_P(DelayedChannel, SteadyStateSineMatchesAnalytic) {
  const Case cs = GetParam();
  PilotParams p;
  p.K_v = 1.8;
  p.T_L = 0.2;
  p.K_m = 2.0;
  p.omega_nm = 10.0;
  p.zeta_nm = 0.25;
  const auto tf = cs.motion ? MotionTf(p) : VisualTf(p);
  const std::complex<double> h = signal::FrequencyResponse(tf, cs.w);
  const Fit f = SineResponse(tf, cs.tau, cs.w);
  EXPECT_NEAR(f.gain / (std::abs(h) * FohGain(cs.w)), 1.0, kGainTol) << cs.name;
  EXPECT_LT(std::abs(f.gain / std::abs(h) - 1.0), std::pow(cs.w * kDt, 2) / 12.0 + kGainTol) << cs.name;
  const double phase_err = WrapPi(f.phase - (std::arg(h) - cs.w * cs.tau));
  const double delay_err = -phase_err / cs.w;  // s, positive = too late
  EXPECT_LT(std::abs(delay_err), kDelayTol) << cs.name << " delay error " << delay_err << " s";
  if (cs.w <= 10.0) EXPECT_LT(std::abs(delay_err), kDelayTolTight) << cs.name << " delay error " << delay_err << " s";
}

INSTANTIATE_TEST_SUITE_P(
    PilotChannels, DelayedChannel,
    ::testing::Values(Case{"visual_0283_w05", 0.283, 0.5, false}, Case{"visual_0283_w2", 0.283, 2.0, false},
                      Case{"visual_0283_w6", 0.283, 6.0, false}, Case{"visual_0283_w10", 0.283, 10.0, false},
                      Case{"visual_0283_w17", 0.283, 17.56, false},  // highest Table 1 frequency
                      Case{"visual_0280_w3", 0.280, 3.0, false},     // whole number of ticks
                      Case{"visual_0005_w3", 0.005, 3.0, false},     // sub-tick (quadratic branch)
                      Case{"motion_0183_w1", 0.183, 1.0, true}, Case{"motion_0183_w5", 0.183, 5.0, true},
                      Case{"motion_0177_w10", 0.177, 10.0, true}),
    [](const auto& info) { return std::string(info.param.name); });

// Half a tick apart must give responses half a tick apart, not the same.
TEST(PilotDelayedChannel, DelayResolvesBelowOneTick) {
  PilotParams p;
  const auto tf = VisualTf(p);
  const double w = 4.0;
  const Fit a = SineResponse(tf, 0.280, w);
  const Fit b = SineResponse(tf, 0.285, w);
  const double dtau = -WrapPi(b.phase - a.phase) / w;
  EXPECT_NEAR(dtau, 0.005, kDelayTolTight);
}

}  // namespace
}  // namespace cybercue::pilot
