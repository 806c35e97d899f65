// Washout tuning (cueing/tune.h): the chain writer round-trips, parameter
// paths, the Schroeder cost against Eq. (1) in closed form, a one-parameter
// tune against a brute-force grid evaluated here with MotionSystem, the
// shipped worked example's best washout re-flown independently (open loop on
// every record and in the closed loop) within the limiter knee and the stroke
// margin, a Pareto front that is non-dominated, 1 vs 2 threads identical, and
// one-line errors for bad specs.
#include "cybercue/cueing/tune.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/error.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/task/run_loop.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kCostTol = 1e-12;  // closed-form cost vs LinearCueResponse
constexpr double kRadTol = 1e-12;   // rad, a run CSV's degrees read back

std::string Cfg(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

void ExpectSameChain(const washout::ChainSpec& a, const washout::ChainSpec& b) {
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (size_t i = 0; i < a.channels.size(); ++i) {
    const auto &x = a.channels[i], &y = b.channels[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.input, y.input);
    EXPECT_EQ(x.output, y.output);
    ASSERT_EQ(x.blocks.size(), y.blocks.size());
    for (size_t k = 0; k < x.blocks.size(); ++k) {
      const auto &p = x.blocks[k], &q = y.blocks[k];
      EXPECT_EQ(p.type, q.type);
      EXPECT_EQ(p.order, q.order);
      if (p.type != washout::BlockSpec::Type::kIntegrator && p.type != washout::BlockSpec::Type::kRateLimit &&
          p.type != washout::BlockSpec::Type::kMagnitudeLimit)
        EXPECT_EQ(p.k, q.k);
      if (p.type == washout::BlockSpec::Type::kHighPass || p.type == washout::BlockSpec::Type::kLowPass) {
        EXPECT_EQ(p.omega, q.omega);
        if (p.order >= 2) EXPECT_EQ(p.zeta, q.zeta);
        if (p.order == 3 && p.type == washout::BlockSpec::Type::kHighPass) EXPECT_EQ(p.omega_b, q.omega_b);
      }
      if (p.type == washout::BlockSpec::Type::kRateLimit) EXPECT_EQ(p.rate, q.rate);
      if (p.type == washout::BlockSpec::Type::kMagnitudeLimit) EXPECT_EQ(p.limit, q.limit);
    }
  }
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(a.shaping.scale[i], b.shaping.scale[i]);
    EXPECT_EQ(a.shaping.limit[i], b.shaping.limit[i]);
  }
  EXPECT_EQ(a.aircraft_point, b.aircraft_point);
  EXPECT_EQ(a.cabin_point, b.cabin_point);
}

// --- the chain writer ---------------------------------------------------------

class ChainRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(ChainRoundTrip, LoadChainSpecReadsBackTheSameChain) {
  testing::TempDir t;
  auto chain = config::LoadChainSpec(Cfg(GetParam()));
  // Values that need all 17 digits, and a limit on one input only.
  if (chain.channels[0].blocks[0].type == washout::BlockSpec::Type::kHighPass)
    chain.channels[0].blocks[0].omega = 0.1 + 0.2;
  chain.shaping.scale[3] = 1.0 / 3.0;
  chain.shaping.limit[1] = 2.0 / 7.0;
  const std::string file = t / "w.yaml";
  testing::WriteFile(file, ChainToYaml(chain, "a comment\nover two lines"));
  ExpectSameChain(config::LoadChainSpec(file), chain);
}

INSTANTIATE_TEST_SUITE_P(ShippedChains, ChainRoundTrip,
                         ::testing::Values("washout/classical.yaml", "washout/eq1-k1-w0.5.yaml",
                                           "washout/eq1-one-to-one.yaml", "washout/eq1-no-motion.yaml"));

TEST(TuneParameters, PathsReachTheirFields) {
  const auto c = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  const std::vector<TuneParameter> p = {{"roll.blocks[0].omega", 0.1, 3},
                                        {"scale.p", 0.1, 1},
                                        {"limit.fx", 1, 20},
                                        {"roll-tilt.blocks[2].rate", 0.01, 1},
                                        {"surge.blocks[0].omega_b", 0.1, 1}};
  const auto d = ApplyParameters(c, p, {2.5, 0.7, 12.0, 0.2, 0.3});
  EXPECT_EQ(d.channels[3].blocks[0].omega, 2.5);
  EXPECT_EQ(d.shaping.scale[3], 0.7);
  EXPECT_EQ(d.shaping.limit[0], 12.0);
  EXPECT_EQ(d.channels[7].blocks[2].rate, 0.2);
  EXPECT_EQ(d.channels[0].blocks[0].omega_b, 0.3);
  for (size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(ParameterValue(d, p[i].path), (std::vector<double>{2.5, 0.7, 12.0, 0.2, 0.3})[i]);
  EXPECT_EQ(ParameterValue(c, "roll.blocks[0].omega"), 1.0);            // the base is untouched
  EXPECT_THROW(ParameterValue(c, "roll.blocks[1].omega"), InputError);  // an integrator has no omega
  EXPECT_THROW(ParameterValue(c, "nope.blocks[0].k"), InputError);
  EXPECT_THROW(ParameterValue(c, "scale.phi"), InputError);
}

TEST(TuneEq1, RecognisesEq1ChainsAndNamesTheirCondition) {
  washout::Condition c;
  ASSERT_TRUE(AsEq1Condition(config::LoadChainSpec(Cfg("washout/eq1-k1-w0.5.yaml")), &c));
  EXPECT_EQ(c.K, 1.0);
  EXPECT_EQ(c.omega, 0.5);
  washout::Condition parsed;
  ASSERT_TRUE(washout::ParseConditionName(c.name, &parsed));
  EXPECT_EQ(parsed.K, c.K);
  EXPECT_EQ(parsed.omega, c.omega);
  EXPECT_FALSE(AsEq1Condition(config::LoadChainSpec(Cfg("washout/classical.yaml")), &c));
}

// --- the objective --------------------------------------------------------------

struct Eq1Case {
  double K, omega;
};
void PrintTo(const Eq1Case& c, std::ostream* os) { *os << "K " << c.K << ", omega " << c.omega; }
class SchroederCost : public ::testing::TestWithParam<Eq1Case> {};

// Hw(j1) = K j/(j + omega) = K (1 + j omega)/(1 + omega^2): gain K/sqrt(1+omega^2),
// phase atan(omega); the cost is ((1-G)/0.4)^2 + (phase/30 deg)^2, and the
// point is the one `cybercue criterion` gives (fidelity::Evaluate).
TEST_P(SchroederCost, EqualsTheClosedFormOfEq1) {
  const auto [K, w] = GetParam();
  const auto chain = washout::Eq1ChainSpec({"c", K, w});
  const auto plat = config::LoadPlatformConfig(Cfg("platform/simona.yaml"));
  TuneObjective o;
  o.criterion_file = Cfg("criteria/schroeder-roll.yaml");
  std::vector<ChannelPoint> pts;
  const double f = FidelityCost(o, chain, plat, &pts);
  const double g = K / std::sqrt(1 + w * w), ph = std::atan(w) * kDeg;
  EXPECT_NEAR(f, std::pow((1 - g) / 0.4, 2) + std::pow(ph / 30.0, 2), kCostTol);
  ASSERT_EQ(pts.size(), 1u);
  const auto crit = config::LoadSchroederCriterion(o.criterion_file);
  const auto cp = fidelity::Evaluate(crit, {"c", K, w});
  EXPECT_NEAR(pts[0].gain, cp.gain, 1e-12);
  EXPECT_NEAR(pts[0].phase_deg, cp.phase_deg, 1e-9);
  EXPECT_EQ(pts[0].region, cp.region);
}

INSTANTIATE_TEST_SUITE_P(SeedAndOthers, SchroederCost,
                         ::testing::Values(Eq1Case{1.0, 0.5}, Eq1Case{0.5, 0.5}, Eq1Case{0.3, 0.02}, Eq1Case{0.8, 2.0},
                                           Eq1Case{1.0, 1e-6}));

TEST(OmctCost, ZeroOnTheChainsOwnResponseAndGrowsAway) {
  const auto plat = config::LoadPlatformConfig(Cfg("platform/simona.yaml"));
  const auto chain = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  TuneObjective o;
  o.type = ObjectiveType::kOmct;
  for (double w : {0.3, 1.0, 3.0}) {
    const auto h = LinearCueResponse(chain, nullptr, Channel::kQ, w)[4];
    o.target.push_back({Channel::kQ, 4, w, std::abs(h), std::arg(h) * kDeg});
  }
  EXPECT_NEAR(FidelityCost(o, chain, plat), 0.0, 1e-20);
  // One target point 6 dB higher: a mean of (6/3)^2 / 3 points.
  o.target[1].gain *= std::pow(10.0, 6.0 / 20.0);
  EXPECT_NEAR(FidelityCost(o, chain, plat), 4.0 / 3.0, 1e-9);
}

// The OMCT objective end to end: a target made from the classical chain with
// scale.p = 0.5 and the roll break frequency 0.7 rad/s (its own response at
// 0.3, 1 and 3 rad/s); a tune of those two parameters from the shipped values,
// on a small motion that leaves the limits far away, finds them again.
TEST(TuneOmctObjective, RecoversTheParametersOfItsTarget) {
  constexpr double kRecoverTol = 2e-3;  // relative, search tolerance
  testing::TempDir t;
  auto truth = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  truth.shaping.scale[3] = 0.5;
  truth.channels[3].blocks[0].omega = 0.7;
  std::string target = "gain_scale_db: 3\nphase_scale_deg: 30\npoints:\n";
  for (double w : {0.3, 1.0, 3.0}) {
    const auto h = LinearCueResponse(truth, nullptr, Channel::kP, w)[3];
    char line[200];
    std::snprintf(line, sizeof line, "  - {input: p, output: p_sim, omega: %.17g, gain: %.17g, phase_deg: %.17g}\n", w,
                  std::abs(h), std::arg(h) * kDeg);
    target += line;
  }
  testing::WriteFile(t / "target.yaml", target);
  std::string csv = "t,fx,fy,fz,p,q,r\n";
  for (int k = 0; k <= 300; ++k)
    csv += std::to_string(k * 0.01) + ",0,0,0," + std::to_string(0.05 * std::sin(k * 0.01)) + ",0,0\n";
  testing::WriteFile(t / "m.csv", csv);
  testing::WriteFile(t / "spec.yaml", "chain: " + Cfg("washout/classical.yaml") +
                                          "\nparameters:\n  - {path: scale.p, min: 0.2, max: 1}\n"
                                          "  - {path: 'roll.blocks[0].omega', min: 0.1, max: 3, log: true}\n"
                                          "motion: {aircraft: [" +
                                          (t / "m.csv") +
                                          "]}\n"
                                          "objective: {type: omct, target: target.yaml}\n"
                                          "search: {global_evals: 60, local_evals: 60, pareto_points: 1}\n");
  const auto spec = LoadTuneSpec(t / "spec.yaml");
  ASSERT_EQ(spec.objective.target.size(), 3u);
  const auto res = RunTune(spec, BuildMotionSet(spec), 1);
  ASSERT_TRUE(res.best.feasible);
  EXPECT_LT(res.best.stroke, 0.1);  // the limits are not what decides here
  EXPECT_NEAR(res.best.x[0] / 0.5, 1.0, kRecoverTol);
  EXPECT_NEAR(res.best.x[1] / 0.7, 1.0, kRecoverTol);
  EXPECT_LT(res.best.cost, res.start.cost);
}

// --- motion records ---------------------------------------------------------------

// The closed-loop record is what `cybercue simulate` flies with the same
// condition, platform, pilot and seed (read back from its run CSV).
TEST(TuneMotion, ClosedLoopRecordEqualsCybercueSimulate) {
  testing::TempDir t;
  const std::string spec_file = t / "spec.yaml";
  testing::WriteFile(spec_file, "platform: " + Cfg("platform/simona-half-stroke.yaml") +
                                    "\nchain: " + Cfg("washout/eq1-k1-w0.5.yaml") +
                                    "\nparameters:\n  - {path: 'roll-eq1.blocks[0].k', min: 0.1, max: 1}\n"
                                    "motion:\n  closed_loop:\n    - {condition: k1-w0.5, runs: 2, seed: 7}\n");
  const auto spec = LoadTuneSpec(spec_file);
  const auto recs = BuildMotionSet(spec, 2);
  ASSERT_EQ(recs.size(), 2u);
  const auto r = testing::RunCybercue("simulate --condition k1-w0.5 --platform " +
                                      Cfg("platform/simona-half-stroke.yaml") + " --seed 8 --out " + (t / "run.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto run = io::ReadRunCsv(t / "run.csv");
  ASSERT_EQ(run.size(), recs[1].motion.size());
  for (size_t k = 0; k < run.size(); ++k) ASSERT_NEAR(recs[1].motion[k].phi, run.phi[k], kRadTol) << k;
  // And the run file as a record gives phi exactly as read, p its central difference.
  const auto fromfile = ReadRunMotion(t / "run.csv", 0.01);
  EXPECT_EQ(fromfile.motion[100].phi, run.phi[100]);
  EXPECT_NEAR(fromfile.motion[100].p, (run.phi[101] - run.phi[99]) / 0.02, 1e-15);
}

TEST(TuneMotion, AircraftFileIntegratesEulerRatesWhenNoAttitude) {
  testing::TempDir t;
  // A constant roll rate p = 0.1 rad/s at zero pitch: phi = 0.1 t exactly
  // (the trapezoid is exact for a constant phi_dot = p).
  std::string csv = "t,fx,fy,fz,p,q,r\n";
  for (int k = 0; k <= 200; ++k) csv += std::to_string(k * 0.01) + ",0,0,0,0.1,0,0\n";
  testing::WriteFile(t / "m.csv", csv);
  const auto rec = ReadAircraftMotionCsv(t / "m.csv", 0.01);
  ASSERT_EQ(rec.motion.size(), 201u);
  EXPECT_NEAR(rec.motion[200].phi, 0.2, 1e-12);
  EXPECT_NEAR(rec.motion[100].p_dot, 0.0, 1e-12);
  testing::WriteFile(t / "bad.csv", "t,fx,fy,fz,p,q,r\n0,0,0,0,0,0,0\n0.02,0,0,0,0,0,0\n0.04,0,0,0,0,0,0\n");
  EXPECT_THROW(ReadAircraftMotionCsv(t / "bad.csv", 0.01), InputError);
}

// The format cue reads: header comments, and a declared total convention
// (JSBSim's accelerometer, fz about -g level) gives the same record as the
// same motion minus level 1 g without a declaration.
TEST(TuneMotion, AircraftFileReadsTheCueFormatAndTheTotalConvention) {
  constexpr double kFzTol = 1e-12;  // one addition of g, rounded
  testing::TempDir t;
  std::string total = "# a recording\n# specific_force: total\nt,fx,fy,fz,p,q,r\n", incremental = "t,fx,fy,fz,p,q,r\n";
  for (int k = 0; k <= 200; ++k) {
    const double dfz = 0.5 * std::sin(0.05 * k), tk = k * 0.01;
    char row[160];
    std::snprintf(row, sizeof row, "%.2f,0.1,0,%.17g,0,0,0\n", tk, dfz - kGravity);
    total += row;
    std::snprintf(row, sizeof row, "%.2f,0.1,0,%.17g,0,0,0\n", tk, dfz);
    incremental += row;
  }
  testing::WriteFile(t / "total.csv", total);
  testing::WriteFile(t / "incremental.csv", incremental);
  const auto a = ReadAircraftMotionCsv(t / "total.csv", 0.01), b = ReadAircraftMotionCsv(t / "incremental.csv", 0.01);
  ASSERT_EQ(a.motion.size(), b.motion.size());
  for (size_t k = 0; k < a.motion.size(); ++k) {
    EXPECT_NEAR(a.motion[k].fz, b.motion[k].fz, kFzTol) << k;
    EXPECT_EQ(a.motion[k].fx, 0.1);
  }
  // A bad cell is named by file, line and column.
  testing::WriteFile(t / "cell.csv", "# c\nt,fx,fy,fz,p,q,r\n0,0,0,0,0,0,0\n0.01,0,x,0,0,0,0\n");
  try {
    ReadAircraftMotionCsv(t / "cell.csv", 0.01);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell.csv:4: column 'fy'"), std::string::npos) << e.what();
  }
  // The total file without its declaration is read as incremental: its fz
  // (about -g) is refused, naming the file and the header comment to add.
  testing::WriteFile(t / "undeclared.csv", total.substr(total.find("t,fx")));
  try {
    ReadAircraftMotionCsv(t / "undeclared.csv", 0.01);
    FAIL() << "an undeclared total-convention file was read as incremental";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("undeclared.csv: fz looks like it includes gravity"), std::string::npos) << m;
    EXPECT_NE(m.find("# specific_force: total"), std::string::npos) << m;
  }
}

// --- the search -------------------------------------------------------------------

// A one-parameter tune: K of Eq. (1) with omega = 0.5 on the half-stroke
// platform and the bank-to-bank manoeuvre. The cost falls with K (G < 1), so
// the optimum is the largest K that keeps the limiter idle. A grid of K,
// flown here through MotionSystem (the limiter's own `limited` flag and the
// legs against the geometry), brackets it.
TEST(TuneSearchTest, OneParameterOptimumMatchesBruteForceGrid) {
  testing::TempDir t;
  const std::string spec_file = t / "spec.yaml";
  testing::WriteFile(spec_file, "platform: " + Cfg("platform/simona-half-stroke.yaml") +
                                    "\nchain: " + Cfg("washout/eq1-k1-w0.5.yaml") +
                                    "\nparameters:\n  - {path: 'roll-eq1.blocks[0].k', min: 0.05, max: 1}\n"
                                    "motion:\n  aircraft: [" +
                                    Cfg("tune/bank-to-bank.csv") +
                                    "]\n"
                                    "search: {global_evals: 40, local_evals: 30, pareto_points: 1}\n");
  const auto spec = LoadTuneSpec(spec_file);
  const auto recs = BuildMotionSet(spec);
  const auto res = RunTune(spec, recs, 1);
  const double knee = spec.platform.limiter.knee;
  ASSERT_EQ(res.stroke_limit, knee);  // knee 0.8 < 1 - 0.05
  // Grid: the largest K whose run keeps the limiter idle.
  constexpr int kGrid = 400;
  constexpr double kLo = 0.05, kHi = 1.0, kStep = (kHi - kLo) / kGrid;
  double k_grid = kLo;
  for (int i = 0; i <= kGrid; ++i) {
    const double K = kLo + i * kStep;
    platform::MotionSystem ms(washout::Eq1ChainSpec({"g", K, 0.5}), spec.platform, 0.01);
    ms.Reset();
    bool limited = false;
    for (const auto& m : recs[0].motion) limited |= ms.Step(m).limited;
    if (limited) break;
    k_grid = K;
  }
  EXPECT_GT(k_grid, kLo);
  EXPECT_LT(k_grid, kHi);  // the constraint binds inside the bounds
  // The tuner's K lies within one grid step below the grid's (4-digit rounding
  // can only move it by 5e-5 relative, towards feasibility).
  const double K = res.best.x[0];
  EXPECT_GE(K, k_grid - 1e-9);
  EXPECT_LE(K, k_grid + kStep);
  EXPECT_NEAR(res.best.stroke, knee, 2e-3);
}

struct ShippedRun {
  TuneSpec spec;
  std::vector<MotionRecord> records;
  TuneResult result;
};
// The shipped worked example with a smaller search budget (a unit test, not
// the benchmark): computed once for the tests below.
const ShippedRun& Shipped() {
  static const ShippedRun r = [] {
    ShippedRun s;
    s.spec = LoadTuneSpec(Cfg("tune/seed-roll-half-stroke.yaml"));
    s.spec.search.global_evals = 50;
    s.spec.search.local_evals = 20;
    s.spec.search.pareto_points = 4;
    s.records = BuildMotionSet(s.spec, 2);
    s.result = RunTune(s.spec, s.records, 2);
    return s;
  }();
  return r;
}

// Independent re-evaluation: the best chain flown through MotionSystem on
// every record, legs checked against the geometry's ends directly.
TEST(TuneShipped, BestWashoutKeepsLimiterIdleAndStrokeMarginOnEveryRecord) {
  const auto& s = Shipped();
  ASSERT_TRUE(s.result.best.feasible);
  const auto chain = ApplyParameters(s.spec.chain, s.spec.parameters, s.result.best.x);
  const auto& g = s.spec.platform.geometry;
  const double margin = s.spec.stroke_margin;
  for (const auto& rec : s.records) {
    platform::MotionSystem ms(chain, s.spec.platform, 0.01);
    ms.Reset();
    const auto l0 = ms.platform().neutral_legs();
    int64_t limited = 0;
    double worst = 1.0;  // smallest remaining fraction of any leg's half-stroke
    for (const auto& m : rec.motion) {
      const auto& out = ms.Step(m);
      limited += out.limited;
      for (int i = 0; i < 6; ++i) {
        const double up = (g.leg_max - out.legs[i]) / (g.leg_max - l0[i]);
        const double down = (out.legs[i] - g.leg_min) / (l0[i] - g.leg_min);
        worst = std::min({worst, up, down});
      }
    }
    EXPECT_EQ(limited, 0) << rec.name;
    EXPECT_GE(worst, margin) << rec.name;
  }
}

// The records were flown open loop (the pilot's motion feedback is not
// re-closed per candidate); the closed loop with the tuned washout on the
// same platform keeps the limiter idle too.
TEST(TuneShipped, ClosedLoopWithTunedWashoutKeepsLimiterIdle) {
  const auto& s = Shipped();
  const auto chain = ApplyParameters(s.spec.chain, s.spec.parameters, s.result.best.x);
  for (const auto& src : s.spec.closed_loop) {
    const auto cfg = config::LoadTaskConfig(src.experiment_file);
    auto motion = config::LoadMotionSetup(cfg, s.spec.platform_file, "");
    motion.chain = chain;
    pilot::SimulatedPilot pilot(config::LoadPilotFile(src.pilot_file), cfg.task.dt, src.seed, true);
    task::RollTrackingTask task(cfg.task, config::ResolveCondition(cfg, src.condition), motion);
    const auto rows = task::RunOffline(task, pilot, cfg.task.ticks());
    int limited = 0;
    for (const auto& r : rows) limited += r.limited;
    EXPECT_EQ(limited, 0) << src.condition;
  }
}

TEST(TuneShipped, ParetoFrontIsNonDominatedAndWithinBudgets) {
  const auto& s = Shipped();
  const auto& r = s.result;
  ASSERT_GE(r.front.size(), 2u);
  for (size_t a : r.front) {
    const auto& e = r.sweep[a];
    EXPECT_TRUE(e.feasible);
    EXPECT_LE(e.stroke, e.budget);
    for (size_t b : r.front) {
      if (a == b) continue;
      const auto& f = r.sweep[b];
      const bool dominated = f.stroke <= e.stroke && f.cost <= e.cost && (f.stroke < e.stroke || f.cost < e.cost);
      EXPECT_FALSE(dominated) << a << " dominated by " << b;
    }
  }
  // By stroke, fidelity improves (cost falls) along the front.
  for (size_t i = 1; i < r.front.size(); ++i) {
    EXPECT_GT(r.sweep[r.front[i]].stroke, r.sweep[r.front[i - 1]].stroke);
    EXPECT_LT(r.sweep[r.front[i]].cost, r.sweep[r.front[i - 1]].cost);
  }
  // The best is at least as good as every feasible sweep point (up to its rounding).
  for (const auto& e : r.sweep)
    if (e.feasible) EXPECT_LE(r.best.cost, e.cost * (1 + 1e-3));
  // The seed's own K = 1, omega = 0.5 does not fit the half-stroke platform with this motion set.
  EXPECT_FALSE(r.start.feasible);
}

TEST(TuneShipped, SameResultOnOneAndTwoThreads) {
  const auto& s = Shipped();
  const auto one = RunTune(s.spec, s.records, 1);
  ASSERT_EQ(one.sweep.size(), s.result.sweep.size());
  EXPECT_EQ(one.best.x, s.result.best.x);
  EXPECT_EQ(one.best.cost, s.result.best.cost);
  for (size_t i = 0; i < one.sweep.size(); ++i) {
    EXPECT_EQ(one.sweep[i].x, s.result.sweep[i].x);
    EXPECT_EQ(one.sweep[i].stroke, s.result.sweep[i].stroke);
  }
  EXPECT_EQ(one.front, s.result.front);
  EXPECT_EQ(one.evaluations, s.result.evaluations);
  // One budget: the second thread measures the records of each candidate.
  auto single = s.spec;
  single.search.pareto_points = 1;
  const auto a = RunTune(single, s.records, 1), b = RunTune(single, s.records, 2);
  EXPECT_EQ(a.best.x, b.best.x);
  EXPECT_EQ(a.best.stroke, b.best.stroke);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

// --- bad specs --------------------------------------------------------------------

struct BadSpec {
  const char* name;
  std::string parameters;  // the parameters: block
  std::string motion;      // the motion: block
  std::string extra;
  const char* key;  // expected in the message
};
void PrintTo(const BadSpec& c, std::ostream* os) { *os << c.name; }
class TuneBadSpec : public ::testing::TestWithParam<BadSpec> {};

TEST_P(TuneBadSpec, OneLineNamingFileAndKey) {
  const auto& c = GetParam();
  testing::TempDir t;
  const std::string f = t / "bad-spec.yaml";
  testing::WriteFile(f, "chain: " + Cfg("washout/eq1-k1-w0.5.yaml") + "\nparameters:\n" + c.parameters + "motion:\n" +
                            c.motion + c.extra);
  try {
    LoadTuneSpec(f);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad-spec.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find(c.key), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

const std::string kGoodParam = "  - {path: 'roll-eq1.blocks[0].k', min: 0.1, max: 1}\n";
const std::string kGoodMotion = "  aircraft: [" + std::string(CYBERCUE_CONFIG_DIR) + "/tune/bank-to-bank.csv]\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, TuneBadSpec,
    ::testing::Values(
        BadSpec{"LoAboveHi", "  - {path: 'roll-eq1.blocks[0].k', min: 2, max: 1}\n", kGoodMotion, "",
                "parameters[0].min"},
        BadSpec{"NotInChain", "  - {path: 'roll.blocks[0].omega', min: 0.1, max: 1}\n", kGoodMotion, "",
                "parameters[0].path"},
        BadSpec{"FieldNotInBlock", "  - {path: 'roll-eq1.blocks[0].zeta', min: 0.1, max: 1}\n", kGoodMotion, "",
                "parameters[0].path"},
        BadSpec{"BlockIndex", "  - {path: 'roll-eq1.blocks[3].k', min: 0.1, max: 1}\n", kGoodMotion, "",
                "parameters[0].path"},
        BadSpec{"NonPositiveOmega", "  - {path: 'roll-eq1.blocks[0].omega', min: 0, max: 1}\n", kGoodMotion, "",
                "parameters[0].min"},
        BadSpec{"Twice", kGoodParam + kGoodParam, kGoodMotion, "", "parameters[1].path"},
        BadSpec{"EmptyMotion", kGoodParam, "  runs: []\n", "", "motion"},
        BadSpec{"MissingFile", kGoodParam, "  runs: [/nonexistent/run.csv]\n", "", "motion.runs"},
        BadSpec{"UnknownCondition", kGoodParam, "  closed_loop:\n    - {condition: k-fast}\n", "",
                "motion.closed_loop[0].condition"},
        BadSpec{"UnknownKey", kGoodParam, kGoodMotion, "objective: {type: schroeder, chanels: [p]}\n",
                "objective.chanels"},
        BadSpec{"UnknownChannel", kGoodParam, kGoodMotion, "objective: {channels: [phi]}\n", "objective.channels"},
        BadSpec{"Margin", kGoodParam, kGoodMotion, "constraints: {stroke_margin: 0.7}\n", "constraints.stroke_margin"},
        BadSpec{"UnknownObjective", kGoodParam, kGoodMotion, "objective: {type: ssq}\n", "objective.type"},
        BadSpec{"PerceivedWithSchroederKey", kGoodParam, kGoodMotion, "objective: {type: perceived, gain_scale: 0.4}\n",
                "objective.gain_scale"},
        BadSpec{"PerceivedZeroFrequency", kGoodParam, kGoodMotion,
                "objective: {type: perceived, frequencies_rad_s: [1, 0]}\n", "objective.frequencies_rad_s"},
        BadSpec{"PerceivedMissingModel", kGoodParam, kGoodMotion,
                "objective: {type: perceived, perception: /nonexistent/p.yaml}\n", "p.yaml"},
        BadSpec{"SchroederWithPerception", kGoodParam, kGoodMotion,
                "objective: {type: schroeder, perception: x.yaml}\n", "objective.perception"}),
    [](const ::testing::TestParamInfo<BadSpec>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace cybercue::cueing
