// Loop analysis against closed forms, and the shipped pilots' loops.
//  * L = K e^(-tau s)/s (pure gain + delay on an integrator): crossover K,
//    PM = 90 deg - K tau, phase crossover pi/(2 tau), GM = 20 log10(w180/K),
//    closed loop unstable iff K tau > pi/2 (two right-half-plane poles).
//  * An unstable aircraft 1/(s - 1) with a gain K: the Nyquist count must use
//    the open-loop RHP pole (stable iff K > 1 for small delay).
//  * The shipped pilots: crossover 1.5-3 rad/s and stable in every condition.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::pilot {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRad2Deg = 180.0 / kPi;
// Hnm at omega_nm = 1e6 rad/s, zeta 0.7 costs 2 zeta w/omega_nm ~ 3e-6 rad
// (2e-4 deg) at w = 2 rad/s; the bisection itself is at machine precision.
constexpr double kFreqRelTol = 1e-6;
constexpr double kPhaseTolDeg = 1e-3;
constexpr double kGainTolDb = 1e-3;
// The phase crossover moves by (Hnm phase)/tau = 2 zeta w180/(omega_nm tau),
// 1.2e-5 relative at tau = 0.12 s:
constexpr double kPhaseCrossRelTol = 5e-5;

const washout::Condition kNoMotion{"no-motion", 0.0, std::numeric_limits<double>::infinity()};

PilotParams GainDelay(double K, double tau) {
  PilotParams p;
  p.K_v = K;
  p.T_L = 0.0;
  p.tau_v = tau;
  p.K_m = 0.0;
  p.omega_nm = 1e6;
  p.zeta_nm = 0.7;
  return p;
}

const signal::TransferFunction kIntegrator{{1.0}, {1.0, 0.0}};

TEST(PilotLoopAnalysis, GainDelayOnIntegratorMatchesClosedForm) {
  for (const auto [K, tau] : {std::pair{2.0, 0.3}, std::pair{1.0, 0.28}, std::pair{3.5, 0.12}}) {
    const LoopFigures f = AnalyzeLoop(GainDelay(K, tau), kIntegrator, kNoMotion);
    for (const LoopMargins* m : {&f.disturbance, &f.target}) {  // no motion: the same loop
      EXPECT_NEAR(m->crossover / K, 1.0, kFreqRelTol);
      EXPECT_NEAR(m->phase_margin_deg, 90.0 - K * tau * kRad2Deg, kPhaseTolDeg);
      const double w180 = kPi / (2.0 * tau);
      EXPECT_NEAR(m->phase_crossover / w180, 1.0, kPhaseCrossRelTol);
      EXPECT_NEAR(m->gain_margin_db, 20.0 * std::log10(w180 / K), kGainTolDb);
      EXPECT_EQ(m->crossings.size(), 1u);
    }
    EXPECT_TRUE(f.stable);
    EXPECT_EQ(f.rhp_closed_loop_poles, 0);
  }
}

TEST(PilotLoopAnalysis, GainDelayBeyondPiOverTwoIsUnstable) {
  const double K = 2.0, tau = 1.0;  // K tau = 2 > pi/2
  const LoopFigures f = AnalyzeLoop(GainDelay(K, tau), kIntegrator, kNoMotion);
  EXPECT_NEAR(f.disturbance.phase_margin_deg, 90.0 - K * tau * kRad2Deg, kPhaseTolDeg);
  EXPECT_FALSE(f.stable);
  // s + K e^(-tau s) = 0 has exactly one RHP pair for pi/2 < K tau < 5 pi/2.
  EXPECT_EQ(f.rhp_closed_loop_poles, 2);
}

TEST(PilotLoopAnalysis, HoldAddsHalfATickOfDelay) {
  const double K = 2.0, tau = 0.3, T = 0.01;
  LoopOptions o;
  o.hold_dt = T;
  const LoopFigures f = AnalyzeLoop(GainDelay(K, tau), kIntegrator, kNoMotion, o);
  // ZOH = sinc(wT/2) e^(-j w T/2): phase -wT/2, gain sinc (1 - 1.7e-5 at w = 2).
  EXPECT_NEAR(f.disturbance.phase_margin_deg, 90.0 - K * (tau + T / 2) * kRad2Deg, 2e-3);
}

TEST(PilotLoopAnalysis, UnstableAircraftCountsOpenLoopPole) {
  const signal::TransferFunction unstable{{1.0}, {1.0, -1.0}};  // 1/(s - 1)
  const LoopFigures good = AnalyzeLoop(GainDelay(2.0, 0.05), unstable, kNoMotion);
  EXPECT_TRUE(good.stable) << good.rhp_closed_loop_poles;
  const LoopFigures bad = AnalyzeLoop(GainDelay(0.5, 0.05), unstable, kNoMotion);
  EXPECT_FALSE(bad.stable);
  EXPECT_EQ(bad.rhp_closed_loop_poles, 1);  // s - 1 + 0.5 e^(-0.05 s) = 0: one real RHP root
}

TEST(PilotLoopAnalysis, TargetLoopIsTheClosedLoopIdentity) {
  // 1/(1 + H_ol,t) must equal (1 + Hc Hpm Hw)/(1 + Hc (Hpv + Hpm Hw)), built
  // here from the pilot_model frequency responses directly.
  PilotParams p;
  p.K_v = 1.8, p.T_L = 0.2, p.K_m = 2.0;
  const signal::TransferFunction hc{{4.627, 9.429826}, {1, 4.646, 7.937, 0}};
  const washout::Condition c{"k1-w0.5", 1.0, 0.5};
  for (double w : {0.3, 1.0, 2.5, 7.0}) {
    const auto Hc = signal::FrequencyResponse(hc, w);
    const auto Hw = signal::FrequencyResponse(washout::RollWashoutTf(c), w);
    const auto lhs = 1.0 / (1.0 + TargetOpenLoop(p, hc, c, w));
    const auto rhs = (1.0 + Hc * Hpm(p, w) * Hw) / (1.0 + Hc * (Hpv(p, w) + Hpm(p, w) * Hw));
    EXPECT_LT(std::abs(lhs - rhs), 1e-12 * std::abs(rhs)) << w;
    EXPECT_LT(std::abs(DisturbanceOpenLoop(p, hc, c, w) - Hc * (Hpv(p, w) + Hpm(p, w) * Hw)), 1e-12);
  }
}

// ---------------------------------------------------------------- shipped pilots

constexpr double kCrossoverLo = 1.5, kCrossoverHi = 3.0;  // rad/s, the requirement
constexpr double kMinPhaseMarginDeg = 30.0;
constexpr double kMinGainMarginDb = 3.0;

struct ShippedCase {
  const char* condition;
  bool hold;
};

void PrintTo(const ShippedCase& c, std::ostream* os) { *os << c.condition << (c.hold ? ", hold" : ""); }

class PilotShippedLoop : public ::testing::TestWithParam<ShippedCase> {};

TEST_P(PilotShippedLoop, CrossoverInRangeAndStable) {
  const auto cfg = config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  const auto cond = config::ResolveCondition(cfg, GetParam().condition);
  const PilotParams p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  LoopOptions o;
  if (GetParam().hold) o.hold_dt = cfg.task.dt;
  const LoopFigures f = AnalyzeLoop(p, signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain), cond, o);
  EXPECT_TRUE(f.stable);
  for (const auto& [name, m] : {std::pair{"disturbance", &f.disturbance}, std::pair{"target", &f.target}}) {
    EXPECT_GE(m->crossover, kCrossoverLo) << name;
    EXPECT_LE(m->crossover, kCrossoverHi) << name;
    EXPECT_GE(m->phase_margin_deg, kMinPhaseMarginDeg) << name;
    EXPECT_GE(m->gain_margin_db, kMinGainMarginDb) << name;
    EXPECT_EQ(m->crossings.size(), 1u) << name;
    std::printf("%-11s %-11s hold=%d  wc %.3f rad/s  PM %.1f deg  GM %.1f dB\n", GetParam().condition, name,
                GetParam().hold, m->crossover, m->phase_margin_deg, m->gain_margin_db);
  }
}

INSTANTIATE_TEST_SUITE_P(AllConditions, PilotShippedLoop,
                         ::testing::Values(ShippedCase{"no-motion", false}, ShippedCase{"k0.5-w0.5", false},
                                           ShippedCase{"k1-w0.5", false}, ShippedCase{"one-to-one", false},
                                           ShippedCase{"no-motion", true}, ShippedCase{"k0.5-w0.5", true},
                                           ShippedCase{"k1-w0.5", true}, ShippedCase{"one-to-one", true}),
                         [](const auto& info) {
                           std::string n = info.param.condition;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n + (info.param.hold ? "_hold" : "");
                         });

}  // namespace
}  // namespace cybercue::pilot
