// The aircraft model: the three integrators against each other, against the
// analytic steady state of the pre-shaped disturbance, and against the
// independent reference run.
#include "cybercue/aircraft/aircraft_model.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::aircraft {
// gtest prints the path's name (not its bytes) in its logs.
static void PrintTo(IntegratorKind k, std::ostream* os) { *os << ToString(k); }
namespace {

constexpr double kAgreeRelTol = 1e-8;  // SUNDIALS vs exact path

task::TaskParams SeedTask() {
  return config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml").task;
}

// A deterministic, stick-like input: sum of a few sines plus steps.
double TestStick(int k) {
  const double t = 0.01 * k;
  return 0.02 * std::sin(1.3 * t) + 0.01 * std::sin(4.1 * t + 0.3) + ((k / 250) % 2 ? 0.005 : -0.005);
}

// The shipped config, with the integrator switched. CVODE Adams restarts at
// order 1 after every per-tick re-init, so it needs tighter tolerances than
// ARKODE for the same global accuracy.
AircraftParams ParamsFor(IntegratorKind kind) {
  auto t = SeedTask();
  t.integrator.kind = kind;
  if (kind == IntegratorKind::kCvode) {
    t.integrator.rtol = 1e-11;
    t.integrator.atol = 1e-13;
  }
  return t.AircraftParamsFor();
}

std::vector<double> RunRoll(IntegratorKind kind, int ticks) {
  AircraftModel m(ParamsFor(kind));
  std::vector<double> phi;
  for (int k = 0; k < ticks; ++k) {
    phi.push_back(m.roll());
    m.Step(TestStick(k));
  }
  EXPECT_FALSE(m.failed());
  return phi;
}

class IntegratorAgreement : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(IntegratorAgreement, SundialsMatchesExactPath) {
  const int n = 9000;
  const auto exact = RunRoll(IntegratorKind::kExact, n);
  const auto other = RunRoll(GetParam(), n);
  double scale = 0, err = 0;
  for (int k = 0; k < n; ++k) {
    scale = std::max(scale, std::abs(exact[k]));
    err = std::max(err, std::abs(exact[k] - other[k]));
  }
  EXPECT_LT(err / scale, kAgreeRelTol) << ToString(GetParam()) << " max err " << err;
}

INSTANTIATE_TEST_SUITE_P(Paths, IntegratorAgreement,
                         ::testing::Values(IntegratorKind::kArkode, IntegratorKind::kCvode));

TEST(AircraftModel, PreshapedDisturbanceGivesTable1RollInSteadyState) {
  // With u = 0, the roll caused by fd_u must converge to the roll-equivalent
  // Table 1 multisine. Eq. (2) has a free integrator, so the response to the
  // start-up transient leaves a constant offset and a decaying part: compare
  // after removing the mean of the difference over the last 81.92 s.
  auto t = SeedTask();
  t.integrator.kind = IntegratorKind::kExact;
  AircraftModel m(t.AircraftParamsFor());
  std::vector<double> diff;
  for (int k = 0; k < 9000; ++k) {
    if (k >= 808) diff.push_back(m.roll() - t.disturbance.Value(0.01 * k));
    m.Step(0.0);
  }
  double mean = 0;
  for (double d : diff) mean += d;
  mean /= static_cast<double>(diff.size());
  double max_dev = 0;
  for (double d : diff) max_dev = std::max(max_dev, std::abs(d - mean));
  const double amp = 0.672 * std::numbers::pi / 180;  // largest disturbance sine
  EXPECT_LT(max_dev, 1e-3 * amp);
}

TEST(AircraftModel, RollRateAndAccelerationAreDerivatives) {
  auto t = SeedTask();
  t.integrator.kind = IntegratorKind::kExact;
  AircraftModel m(t.AircraftParamsFor());
  std::vector<double> phi, p;
  for (int k = 0; k < 2000; ++k) {
    phi.push_back(m.roll());
    p.push_back(m.roll_rate());
    m.Step(0.01);  // constant stick keeps p smooth
  }
  // Central differences of phi approximate p to O(dt^2).
  for (int k = 100; k < 1999; k += 97) EXPECT_NEAR((phi[k + 1] - phi[k - 1]) / 0.02, p[k], 1e-4 * (1 + std::abs(p[k])));
}

TEST(AircraftModel, ReproducesIndependentReferenceRun) {
  // tests/data/replay-k1-w0.5.csv: computed by an adaptive RK solver at rtol 1e-11.
  const auto ref = io::ReadRunCsv(std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv");
  constexpr double kPhiTolDeg = 1e-6;
  for (auto kind : {IntegratorKind::kExact, IntegratorKind::kArkode, IntegratorKind::kCvode}) {
    AircraftModel m(ParamsFor(kind));
    double err = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
      err = std::max(err, std::abs(m.roll() - ref.phi[k]) * 180 / std::numbers::pi);
      m.Step(ref.u[k]);
    }
    EXPECT_LT(err, kPhiTolDeg) << ToString(kind);
  }
}

TEST(AircraftModel, RejectsImproperModel) {
  auto t = SeedTask();
  t.aircraft_tf = {{1, 0, 0, 0, 0}, {1, 1, 1, 1}};
  EXPECT_THROW(AircraftModel m(t.AircraftParamsFor()), std::invalid_argument);
}

TEST(AircraftModel, AnyProperModelWorks) {
  // A biproper first-order model with the exact path: phi = 2 u + ... ; ZOH of
  // (2s + 3)/(s + 1) for a unit step from rest: phi(t) = 3 - e^{-t} (t > 0).
  task::TaskParams t;
  t.aircraft_tf = {{2, 3}, {1, 1}};
  t.integrator.kind = IntegratorKind::kExact;
  AircraftModel m(t.AircraftParamsFor());
  for (int k = 0; k < 100; ++k) m.Step(1.0);
  EXPECT_NEAR(m.roll(), 3 - std::exp(-1.0), 1e-12);
}

}  // namespace
}  // namespace cybercue::aircraft
