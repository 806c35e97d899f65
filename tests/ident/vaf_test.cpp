// The identifier's VAFs (ident::ComputeVafs): the total, each
// channel alone, and the partial channel VAFs, against cases whose answer is
// known analytically.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cybercue/ident/identifier.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kExact = 1e-9;  // %, identities that hold to rounding
constexpr size_t kN = 8192;      // one base period at 100 Hz
constexpr double kDt = 0.01;     // s

// A sine at harmonic n of the 81.92 s base period: sines of different
// harmonics are exactly orthogonal over the window (uncorrelated).
std::vector<double> Sine(double amp, int n, double phase) {
  std::vector<double> x(kN);
  const double w = 2.0 * std::numbers::pi * n / (kN * kDt);
  for (size_t k = 0; k < kN; ++k) x[k] = amp * std::sin(w * static_cast<double>(k) * kDt + phase);
  return x;
}

std::vector<double> Sum(const std::vector<double>& a, const std::vector<double>& b, double cb = 1.0) {
  std::vector<double> s(a.size());
  for (size_t k = 0; k < a.size(); ++k) s[k] = a[k] + cb * b[k];
  return s;
}

// One channel switched off (motion output 0): the motion channel explains
// nothing, alone or partially; the visual channel's VAFs are the total.
TEST(Vaf, OneChannelSwitchedOff) {
  const auto a = Sine(1.0, 6, 0.3), n = Sine(0.4, 23, 1.1);
  const auto u = Sum(a, n);
  const std::vector<double> off(kN, 0.0);
  const Vaf v = ComputeVafs(u, a, off);
  const double total = 100.0 * 1.0 / (1.0 + 0.16);  // var a / var u
  EXPECT_NEAR(v.total, total, kExact);
  EXPECT_NEAR(v.visual, total, kExact);
  EXPECT_NEAR(v.visual_partial, total, kExact);
  EXPECT_NEAR(v.motion, 0.0, kExact);
  EXPECT_NEAR(v.motion_partial, 0.0, kExact);
  // And the other way round.
  const Vaf w = ComputeVafs(u, off, a);
  EXPECT_NEAR(w.motion_partial, total, kExact);
  EXPECT_NEAR(w.visual_partial, 0.0, kExact);
}

// Two channels with uncorrelated outputs a, b and an uncorrelated remnant n,
// u = a + b + n, variances va, vb, vn:
//   alone:   visual = va/(va+vb+vn), motion = vb/(va+vb+vn) (they add to the total);
//   partial: visual = va/(va+vn),    motion = vb/(vb+vn).
TEST(Vaf, UncorrelatedChannels) {
  const double A = 1.0, B = 0.6, C = 0.5;
  const auto a = Sine(A, 5, 0.2), b = Sine(B, 13, -0.7), n = Sine(C, 37, 2.0);
  const auto u = Sum(Sum(a, b), n);
  const Vaf v = ComputeVafs(u, a, b);
  const double va = A * A / 2, vb = B * B / 2, vn = C * C / 2, vu = va + vb + vn;
  EXPECT_NEAR(v.total, 100.0 * (va + vb) / vu, kExact);
  EXPECT_NEAR(v.visual, 100.0 * va / vu, kExact);
  EXPECT_NEAR(v.motion, 100.0 * vb / vu, kExact);
  EXPECT_NEAR(v.visual + v.motion, v.total, kExact);
  EXPECT_NEAR(v.visual_partial, 100.0 * va / (va + vn), kExact);
  EXPECT_NEAR(v.motion_partial, 100.0 * vb / (vb + vn), kExact);
}

// Why the literal motion VAF is near zero or negative in the tracking task: a
// motion channel that partly cancels the visual one (here -0.5 a, correlated
// with it) has a negative "alone" VAF, yet explains a known share of what the
// visual channel leaves: 1 - vn/(0.25 va + vn).
TEST(Vaf, CancellingChannelIsNegativeAloneButPositivePartial) {
  const auto a = Sine(1.0, 6, 0.3), n = Sine(0.3, 41, 0.9);
  const auto m = Sum(std::vector<double>(kN, 0.0), a, -0.5);
  const auto u = Sum(Sum(a, m), n);  // 0.5 a + n
  const Vaf v = ComputeVafs(u, a, m);
  const double va = 0.5, vn = 0.045;
  EXPECT_NEAR(v.motion, 100.0 * (1.0 - (va + vn) / (0.25 * va + vn)), kExact);
  EXPECT_LT(v.motion, -100.0);
  EXPECT_NEAR(v.motion_partial, 100.0 * 0.25 * va / (0.25 * va + vn), kExact);
  EXPECT_NEAR(v.total, 100.0 * 0.25 * va / (0.25 * va + vn), kExact);
}

// The identifier reports them: the visual model (motion switched off) on a
// no-motion run gives motion_partial 0 and visual_partial = total.
TEST(Vaf, IdentifierVisualModelHasNoMotionContribution) {
  const auto cfg = test::Config();
  auto p = test::TruePilot("no-motion");
  p.remnant.K_n = test::RemnantGain80("no-motion");
  const auto run = test::SimulateRun(cfg, "no-motion", p, 0.01, 1, 3, true);
  const Result r = Identify(std::vector<RunSignals>{run});
  ASSERT_EQ(r.model, ModelKind::kVisual);
  EXPECT_NEAR(r.vaf_unclipped.visual_partial, r.vaf_unclipped.total, kExact);
  EXPECT_NEAR(r.vaf_unclipped.visual, r.vaf_unclipped.total, kExact);
  EXPECT_NEAR(r.vaf_unclipped.motion_partial, 0.0, kExact);
  EXPECT_GT(r.vaf.total, 60.0);
}

}  // namespace
}  // namespace cybercue::ident
