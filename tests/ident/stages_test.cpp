// The identifier's stages, each on its own (ident/stages.h):
// global search and polish on functions whose minima are known, the AR noise
// model on synthetic AR processes, the covariance of a least-squares problem
// whose Hessian is known in closed form (and its sandwich correction against
// the Bartlett-weighted autocorrelation sum of an AR(1) residual), and the
// VAFs of perfect fits.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "cybercue/ident/stages.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "ident_test_support.h"

namespace cybercue::ident {
// The global method's name, for gtest's test names and its printer (not the
// enum's bytes); the anonymous namespaces below are not searched for an
// ident:: type's PrintTo.
static std::string MethodName(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::kMlslLds:
      return "mlsl_lds";
    case GlobalMethod::kMlsl:
      return "mlsl";
    case GlobalMethod::kCrs2:
      return "crs2";
  }
  return "unknown";
}
static void PrintTo(GlobalMethod m, std::ostream* os) { *os << MethodName(m); }
}  // namespace cybercue::ident

namespace cybercue::ident {
namespace {

constexpr double kPolishTol = 1e-6;  // BOBYQA at xtol_rel 1e-9 on a quadratic
constexpr double kGlobalTol = 1e-3;  // the global search's local stages stop at xtol_rel 1e-4

// g(x) = (x^2 - 1)^2 + 0.3 x on [-2, 2]: two minima, the global one near -1.04
// and a local one near +0.96.
double G(double x) { return (x * x - 1.0) * (x * x - 1.0) + 0.3 * x; }
// Root of g'(x) = 4x^3 - 4x + 0.3 in [a, b] by bisection (independent of NLopt).
double GPrimeRoot(double a, double b) {
  auto d = [](double x) { return 4.0 * x * x * x - 4.0 * x + 0.3; };
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((d(a) < 0) == (d(m) < 0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

TEST(Polish, FindsTheMinimumOfAQuadraticAndStopsAtABound) {
  const std::vector<double> m = {0.3, -1.2, 2.5};
  const Objective f = [&](const std::vector<double>& x) {
    double s = 0;
    for (size_t i = 0; i < x.size(); ++i) s += (i + 1.0) * (x[i] - m[i]) * (x[i] - m[i]);
    return s;
  };
  // Box holds the first two minima; the third lies beyond hi = 2.
  const SearchBox box{{-3, -3, -3}, {3, 3, 2}};
  const auto x = Polish(f, box, {0, 0, 0}, {0.1, 0.1, 0.1}, 2000);
  EXPECT_NEAR(x[0], m[0], kPolishTol);
  EXPECT_NEAR(x[1], m[1], kPolishTol);
  EXPECT_NEAR(x[2], 2.0, kPolishTol);
}

TEST(Polish, StaysInTheLocalBasin) {
  const Objective f = [](const std::vector<double>& x) { return G(x[0]); };
  const auto x = Polish(f, {{-2}, {2}}, {1.5}, {0.05}, 2000);
  EXPECT_NEAR(x[0], GPrimeRoot(0.5, 1.5), kPolishTol);
}

class Global : public ::testing::TestWithParam<GlobalMethod> {};

TEST_P(Global, FindsTheGlobalMinimumOfABimodalFunction) {
  // Separable in 2-D: four basins, the global one at (x*, x*).
  const Objective f = [](const std::vector<double>& x) { return G(x[0]) + G(x[1]); };
  GlobalSearchOptions o;
  o.method = GetParam();
  o.max_evaluations = 1000;
  o.seed = 3;
  const auto x = GlobalSearch(f, {{-2, -2}, {2, 2}}, o);
  const double xs = GPrimeRoot(-1.5, -0.5);
  EXPECT_NEAR(x[0], xs, kGlobalTol);
  EXPECT_NEAR(x[1], xs, kGlobalTol);
  // Same seed, same answer.
  EXPECT_EQ(GlobalSearch(f, {{-2, -2}, {2, 2}}, o), x);
}

INSTANTIATE_TEST_SUITE_P(Methods, Global,
                         ::testing::Values(GlobalMethod::kMlsl, GlobalMethod::kMlslLds, GlobalMethod::kCrs2),
                         [](const auto& info) { return MethodName(info.param); });

// AR(p) process x[k] = sum a_i x[k-i] + e[k] from the project's seeded
// Gaussian generator.
std::vector<double> ArProcess(const std::vector<double>& a, size_t n, uint64_t seed) {
  pilot::GaussianNoise g(seed);
  std::vector<double> x(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    double v = g.Next();
    for (size_t i = 1; i <= a.size() && i <= k; ++i) v += a[i - 1] * x[k - i];
    x[k] = v;
  }
  return x;
}

TEST(EstimateArNoise, RecoversAr1AndAr2Coefficients) {
  constexpr size_t kN = 200000;
  const double tol = 4.0 / std::sqrt(static_cast<double>(kN));  // ~4 standard errors
  const auto a1 = EstimateArNoise(ArProcess({0.9}, kN, 11), 1);
  ASSERT_EQ(a1.size(), 1u);
  EXPECT_NEAR(a1[0], 0.9, tol);
  const auto a2 = EstimateArNoise(ArProcess({0.5, -0.3}, kN, 12), 2);
  ASSERT_EQ(a2.size(), 2u);
  EXPECT_NEAR(a2[0], 0.5, tol);
  EXPECT_NEAR(a2[1], -0.3, tol);
  // White noise: no correlation to model.
  EXPECT_NEAR(EstimateArNoise(ArProcess({}, kN, 13), 1)[0], 0.0, tol);
}

// The iteration around EstimateArNoise: a residual that the refit changes
// once (AR(1) 0.5, then 0.9) settles after two refits on the second
// process's coefficient; a residual the refit does not change stops after one.
TEST(FitArNoise, IteratesToTheFixedPointOfTheRefit) {
  constexpr size_t kN = 200000;
  const double tol = 4.0 / std::sqrt(static_cast<double>(kN));
  const std::vector<double> first = ArProcess({0.5}, kN, 21), second = ArProcess({0.9}, kN, 22);
  int refits = 0, whitened = 0;
  std::vector<double> last_whitening;
  ArRefit fit;
  fit.residual = [&] { return refits == 0 ? first : second; };
  fit.whiten = [&](const std::vector<double>& ar) {
    ++whitened;
    last_whitening = ar;
  };
  fit.refit = [&](int round) {
    EXPECT_EQ(round, refits);
    ++refits;
  };
  const std::vector<double> ar = FitArNoise(1, fit);
  ASSERT_EQ(ar.size(), 1u);
  EXPECT_NEAR(ar[0], 0.9, tol);
  EXPECT_EQ(refits, 2);
  EXPECT_EQ(last_whitening, ar);  // the evaluator is left whitened by the result
  EXPECT_EQ(whitened, 6);         // unwhitened and whitened in each of three rounds

  refits = 0;
  fit.residual = [&] { return second; };
  EXPECT_NEAR(FitArNoise(1, fit)[0], 0.9, tol);
  EXPECT_EQ(refits, 1);
}

TEST(FitArNoise, OrderZeroIsWhiteWithoutACallAndTheOrderIsCappedAtTen) {
  int calls = 0;
  ArRefit fit;
  fit.residual = [&] {
    ++calls;
    return ArProcess({0.7}, 20000, 23);
  };
  fit.whiten = [&](const std::vector<double>&) { ++calls; };
  fit.refit = [&](int) { ++calls; };
  EXPECT_TRUE(FitArNoise(0, fit).empty());
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(FitArNoise(15, fit).size(), 10u);
}

// Median relative error by hand: estimates 1, 2, NaN and 0 against a model
// of 1.1 give 0.1 and 0.45 (NaN and 0 skipped), median 0.275; with a motion
// channel of estimate 1 against 1.5 four errors of 0.5 join them, median 0.5.
TEST(DescribingFunctionError, MedianOfTheRelativeErrorsSkippingUnusablePoints) {
  constexpr double kTol = 1e-12;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<FrfPoint> pts;
  for (double est : {1.0, 2.0, nan, 0.0}) {
    FrfPoint q;
    q.omega = 1.0 + static_cast<double>(pts.size());
    q.hpv = {est, 0.0};
    q.hpm = {1.0, 0.0};
    pts.push_back(q);
  }
  const Response model = [](double) { return std::complex<double>(1.1, 0.0); };
  EXPECT_NEAR(DescribingFunctionError(pts, model, {}), 0.275, kTol);
  const Response hpm = [](double) { return std::complex<double>(1.5, 0.0); };
  EXPECT_NEAR(DescribingFunctionError(pts, model, hpm), 0.5, kTol);
  EXPECT_TRUE(std::isnan(DescribingFunctionError({}, model, hpm)));
}

// Least squares y = J b + r with orthogonal regressors: the cost
// 0.5 |y - J b|^2 is a quadratic whose Hessian J'J is diag(A_i^2 N / 2)
// exactly (whole periods of sines), so the Cramer-Rao bound is
// sigma^2 * 2 / (A_i^2 N) on the diagonal and 0 off it.
TEST(EstimateCovariance, WhiteBoundOfAKnownQuadratic) {
  constexpr size_t kN = 8192;
  constexpr double kA1 = 2.0, kA2 = 0.5, kSigma2 = 0.25;
  constexpr double kRel = 1e-9;
  Eigen::MatrixXd J(kN, 2);
  for (size_t k = 0; k < kN; ++k) {
    const double ph = 2.0 * std::numbers::pi * static_cast<double>(k) / kN;
    J(static_cast<long>(k), 0) = kA1 * std::sin(7.0 * ph);
    J(static_cast<long>(k), 1) = kA2 * std::cos(19.0 * ph);
  }
  std::vector<double> r = ArProcess({}, kN, 5);
  double g0 = 0;
  for (double& v : r) {
    v *= std::sqrt(kSigma2);
    g0 += v * v;
  }
  g0 /= kN;
  const Covariance c = EstimateCovariance(J, r, kSigma2);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.white(0, 0), kSigma2 * 2.0 / (kA1 * kA1 * kN), kRel * c.white(0, 0));
  EXPECT_NEAR(c.white(1, 1), kSigma2 * 2.0 / (kA2 * kA2 * kN), kRel * c.white(1, 1));
  EXPECT_NEAR(c.white(0, 1), 0.0, kRel * c.white(0, 0));
  // A white residual needs no correction: the sandwich is the white bound
  // with the residual's own variance, to the sampling error of its
  // autocorrelations (~1/sqrt(N) per lag over a few lags).
  constexpr double kWhiteSandwichTol = 0.1;
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(c.sandwich(i, i) / (c.white(i, i) * g0 / kSigma2), 1.0, kWhiteSandwichTol) << i;
}

// The mean of an AR(1) residual (a constant regressor): its variance is the
// white bound times sum_l w_l a^|l|, the Bartlett-weighted autocorrelation
// sum for the lag window L the estimator chose (-> (1 + a)/(1 - a) = 19 for
// large L).
TEST(EstimateCovariance, SandwichInflatesByTheAutocorrelationSum) {
  constexpr size_t kN = 200000;
  constexpr double kA = 0.9;
  constexpr double kRel = 0.1;  // autocorrelation estimates over ~150 lags
  Eigen::MatrixXd J = Eigen::MatrixXd::Ones(kN, 1);
  const std::vector<double> r = ArProcess({kA}, kN, 21);
  double g0 = 0;
  for (double v : r) g0 += v * v;
  g0 /= kN;
  const Covariance c = EstimateCovariance(J, r, g0);
  ASSERT_TRUE(c.valid);
  const int L = c.hac_lag;
  EXPECT_GT(L, 20);  // the correlation lasts ~ -ln(2/sqrt(N))/-ln(a) = 48 lags
  double expected = 1.0;
  for (int l = 1; l <= L; ++l) expected += 2.0 * (1.0 - static_cast<double>(l) / (L + 1)) * std::pow(kA, l);
  const double ratio = c.sandwich(0, 0) / c.white(0, 0);
  EXPECT_NEAR(ratio, expected, kRel * expected);
  EXPECT_NEAR(ratio, (1.0 + kA) / (1.0 - kA), 0.15 * 19.0);
}

TEST(EstimateCovariance, SingularJacobianIsNotValid) {
  Eigen::MatrixXd J(100, 2);
  for (int k = 0; k < 100; ++k) J(k, 0) = J(k, 1) = std::sin(0.1 * k);
  const Covariance c = EstimateCovariance(J, std::vector<double>(100, 0.01), 1e-4);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.hac_lag, 0);
}

TEST(Vaf, PerfectFitIs100PercentAndClippingOnlyRaisesNegatives) {
  constexpr double kExact = 1e-9;  // %
  constexpr size_t kN = 4096;
  std::vector<double> a(kN), b(kN), u(kN), zero(kN, 0.0);
  for (size_t k = 0; k < kN; ++k) {
    a[k] = std::sin(0.01 * k);
    b[k] = 0.3 * std::cos(0.07 * k);
    u[k] = a[k] + b[k];
  }
  // One channel reproduces u exactly.
  const Vaf one = ComputeVafs(a, a, zero);
  EXPECT_NEAR(one.total, 100.0, kExact);
  EXPECT_NEAR(one.visual, 100.0, kExact);
  // Two channels that sum to u: the total and both partials are 100 %.
  const Vaf two = ComputeVafs(u, a, b);
  EXPECT_NEAR(two.total, 100.0, kExact);
  EXPECT_NEAR(two.visual_partial, 100.0, kExact);
  EXPECT_NEAR(two.motion_partial, 100.0, kExact);
  Vaf v;
  v.total = 55.0;
  v.visual = -3.0;
  v.motion = 0.0;
  v.visual_partial = -0.1;
  v.motion_partial = 12.0;
  const Vaf c = ClipAtZero(v);
  EXPECT_EQ(c.total, 55.0);
  EXPECT_EQ(c.visual, 0.0);
  EXPECT_EQ(c.motion, 0.0);
  EXPECT_EQ(c.visual_partial, 0.0);
  EXPECT_EQ(c.motion_partial, 12.0);
}

}  // namespace
}  // namespace cybercue::ident

namespace cybercue::ident {
namespace {

// The VAFs and the remnant Identify() reports are those of its estimate: the
// model simulated at the reported parameters (SimulateModel, an independent
// path: whole-run channels) gives the same VAFs over the window, with and
// without the noise model (the covariance stage evaluates perturbed
// parameters; the VAF stage must not use what it leaves behind).
class VafAtTheEstimate : public ::testing::TestWithParam<int> {};

TEST_P(VafAtTheEstimate, MatchesTheSimulatedModel) {
  constexpr double kTol = 1e-7;  // %, rounding of two evaluation orders
  const auto cfg = test::Config();
  const Data d = PrepareData({test::SimulateRun(cfg, "k1-w0.5", test::TruePilot("k1-w0.5"), 0.01, 1, 3, true)}, {});
  Options o;
  o.noise_ar_order = GetParam();
  const Result r = Identify(d, o);
  const ModelOutput m = SimulateModel(d, r.params);
  auto window = [&](const std::vector<double>& x) {
    return std::vector<double>(x.begin() + static_cast<long>(d.window_begin), x.end());
  };
  const Vaf v = ComputeVafs(window(d.u), window(m.visual), window(m.motion));
  EXPECT_NEAR(r.vaf_unclipped.total, v.total, kTol);
  EXPECT_NEAR(r.vaf_unclipped.visual, v.visual, kTol);
  EXPECT_NEAR(r.vaf_unclipped.motion, v.motion, kTol);
  EXPECT_NEAR(r.vaf_unclipped.visual_partial, v.visual_partial, kTol);
  EXPECT_NEAR(r.vaf_unclipped.motion_partial, v.motion_partial, kTol);
}

INSTANTIATE_TEST_SUITE_P(NoiseModel, VafAtTheEstimate, ::testing::Values(0, 1));

}  // namespace
}  // namespace cybercue::ident

namespace cybercue::ident {
namespace {

// NLopt refuses a start point outside its box ("bounds i fail lo <= x <= hi",
// std::invalid_argument), and BOBYQA can return a point a rounding error
// outside it, which the next polish used to get unchanged. Every start is
// clamped into the box first: a start outside a bound, by one ulp or by a
// lot, gives the minimum from the clamped start, inside the box, and no
// exception.
struct OutsideStart {
  const char* name;
  double x0;  // start of the one coordinate, box [0.02, 1.5]
};

void PrintTo(const OutsideStart& c, std::ostream* os) { *os << c.name; }

class PolishOutsideStart : public ::testing::TestWithParam<OutsideStart> {};

TEST_P(PolishOutsideStart, IsClampedAndFindsTheMinimum) {
  constexpr double kLo = 0.02, kHi = 1.5;
  const SearchBox box{{kLo, -1.0}, {kHi, 1.0}};
  // Minimum inside the box at (0.7, 0.25).
  const Objective f = [](const std::vector<double>& x) {
    return (x[0] - 0.7) * (x[0] - 0.7) + 3.0 * (x[1] - 0.25) * (x[1] - 0.25);
  };
  std::vector<double> x;
  EXPECT_NO_THROW(x = Polish(f, box, {GetParam().x0, 0.0}, {0.05, 0.05}, 2000));
  ASSERT_EQ(x.size(), 2u);
  EXPECT_GE(x[0], kLo);
  EXPECT_LE(x[0], kHi);
  EXPECT_NEAR(x[0], 0.7, kPolishTol);
  EXPECT_NEAR(x[1], 0.25, kPolishTol);
}

TEST_P(PolishOutsideStart, AtAMinimumBeyondTheBoundStaysOnIt) {
  constexpr double kLo = 0.02, kHi = 1.5;
  const SearchBox box{{kLo}, {kHi}};
  // Minimum beyond the upper bound: the answer is the bound itself, never past it.
  const Objective f = [](const std::vector<double>& x) { return (x[0] - 2.0) * (x[0] - 2.0); };
  std::vector<double> x;
  EXPECT_NO_THROW(x = Polish(f, box, {GetParam().x0}, {0.05}, 2000));
  ASSERT_EQ(x.size(), 1u);
  EXPECT_LE(x[0], kHi);
  EXPECT_NEAR(x[0], kHi, kPolishTol);
}

INSTANTIATE_TEST_SUITE_P(Starts, PolishOutsideStart,
                         ::testing::Values(OutsideStart{"OneUlpAboveHi", std::nextafter(1.5, 2.0)},
                                           OutsideStart{"OneUlpBelowLo", std::nextafter(0.02, 0.0)},
                                           OutsideStart{"FarAboveHi", 40.0}, OutsideStart{"FarBelowLo", -7.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// The identifier's local search from a user start outside the bounds (no
// global stage): every start it passes on is clamped, and the result is the
// one from the clamped start.
TEST(IdentifyOutsideStart, LocalSearchFromAStartOutsideTheBoundsRuns) {
  const auto cfg = test::Config();
  const Data d = PrepareData({test::SimulateRun(cfg, "k1-w0.5", test::TruePilot("k1-w0.5"), 0.01, 1, 3, false)}, {});
  Options o;
  o.global_search = false;
  pilot::PilotParams start = test::TruePilot("k1-w0.5");
  start.zeta_nm = std::nextafter(o.bounds.hi[kZetaNm], 10.0);  // a rounding error above
  start.omega_nm = o.bounds.lo[kOmegaNm] - 3.0;                // a lot below
  start.tau_v = 2.0;                                           // a lot above
  o.initial = start;
  Result r;
  EXPECT_NO_THROW(r = Identify(d, o));
  const auto v = ToArray(r.params);
  for (int i = 0; i < kNumParams; ++i) {  // the multimodal model: all seven free
    EXPECT_GE(v[i], o.bounds.lo[i]) << kParamNames[i];
    EXPECT_LE(v[i], o.bounds.hi[i]) << kParamNames[i];
  }
}

}  // namespace
}  // namespace cybercue::ident
