// The MPC cueing block: its QP against the unconstrained closed form, its
// constraints on violent inputs (exact IK leg lengths), zero allocation per
// tick, the fallback path, the chain file and its bad-input lines.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <ostream>
#include <string>

#include "common/rt_counters.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/error.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/washout/chain.h"

namespace cybercue::mpc {
namespace {

constexpr double kDt = 0.01;
const std::string kConfig = CYBERCUE_CONFIG_DIR;

MpcSpec LoadSpec(const std::string& file = kConfig + "/washout/mpc.yaml") {
  RegisterMpcChainType();
  auto map = io::YamlMap::LoadFile(file);
  return MpcSpecFromYaml(map);
}

// Writes a chain file to the test's temporary directory, its relative paths
// made absolute (the shipped config's).
std::string WriteChain(const std::string& name, std::string text) {
  for (const std::string rel : {"../platform/", "../perception/"}) {
    const auto at = text.find(rel);
    if (at != std::string::npos) text.replace(at, rel.size(), kConfig + "/" + rel.substr(3));
  }
  const std::string f = testing::TempDir() + "mpc-" + name + ".yaml";
  std::ofstream(f) << text;
  return f;
}

// An unconstrained problem: the QP's first move equals H^-1 (-g)'s first move.
TEST(MpcQp, MatchesUnconstrainedClosedForm) {
  constexpr double kTol = 1e-4;  // relative, of the move; eps_abs 1e-9 below
  MpcSpec s = LoadSpec();
  for (auto& v : s.position) v = 1e3;
  for (auto& v : s.velocity) v = 1e3;
  for (auto& v : s.acceleration) v = 1e3;
  s.tilt_angle = s.tilt_rate = 1e3;
  s.rotation_threshold = 0.0;  // unchecked: every limit far away
  s.leg_min = -1e4;
  s.leg_max = 1e4;
  s.leg_speed_max = 1e4;
  s.eps_abs = 1e-10;
  s.max_iter = 200;
  MpcPlanner p(s, kDt);
  washout::AircraftMotion m;
  m.fx = 0.5;
  m.p = 0.05;
  m.fy = -0.2;
  for (int k = 0; k < 30; ++k) {
    const Eigen::VectorXd want = p.UnconstrainedFirstMove(m);
    p.Step(m);
    ASSERT_EQ(p.counters().fallbacks, 0u) << k;
    const Eigen::VectorXd got = p.last_solution().head(kInputs);
    EXPECT_LE((got - want).norm(), kTol * std::max(1.0, want.norm())) << "tick " << k << "\n"
                                                                      << got.transpose() << "\n"
                                                                      << want.transpose();
  }
  // And the surge step is cued (positive surge or pitch tilt).
  EXPECT_GT(p.perceived_sim()(0), 0.0);
}

// Violent inputs: every tick, exact IK legs within range and every limit held.
TEST(MpcConstraints, HoldEveryTickOnViolentInputs) {
  constexpr double kTolPos = 1e-5;  // m, rad: the QP's feasibility tolerance (solver.eps_abs)
  const MpcSpec s = LoadSpec();
  const auto plat = config::LoadPlatformConfig(kConfig + "/platform/simona.yaml");
  const platform::StewartPlatform sp(plat.geometry);
  MpcPlanner p(s, kDt);
  washout::AircraftMotion m;
  double peak_use = 0.0;
  // 12 s: each axis flips 7-27 times (every constraint is reached within the
  // first flips; 30 s took 7.6 s here and 52 s under ASan for the same checks).
  for (int k = 0; k < 1200; ++k) {
    const double t = k * kDt;
    // Steps of +-8 m/s^2, +-1 rad/s that flip every 0.7-1.3 s, all axes.
    const double sq = std::sin(2 * M_PI * t / 1.7) > 0 ? 1.0 : -1.0;
    m.fx = 8.0 * sq;
    m.fy = -6.0 * (std::sin(2 * M_PI * t / 1.3) > 0 ? 1.0 : -1.0);
    m.fz = 5.0 * std::sin(2 * M_PI * t / 0.9);
    m.p = 1.0 * sq;
    m.q = -0.8 * (std::sin(2 * M_PI * t / 2.3) > 0 ? 1.0 : -1.0);
    m.r = 0.7 * std::sin(2 * M_PI * t / 3.1);
    const washout::Pose q = p.Step(m);
    const washout::Pose v = p.velocity();
    for (int i = 0; i < 6; ++i) {
      ASSERT_LE(std::abs(q(i)), s.position[static_cast<size_t>(i)] + kTolPos)
          << "tick " << k << " dof " << i << " fallbacks " << p.counters().fallbacks;
      ASSERT_LE(std::abs(v(i)), s.velocity[static_cast<size_t>(i)] + kTolPos) << "tick " << k << " dof " << i;
    }
    platform::Legs legs;
    platform::Jacobian jac;
    sp.InverseKinematics(q, &legs, &jac);
    ASSERT_TRUE(sp.InRange(legs)) << "tick " << k;
    const platform::Legs speed = jac * v;
    ASSERT_LE(speed.cwiseAbs().maxCoeff(), plat.geometry.leg_speed_max) << "tick " << k;
    peak_use = std::max(peak_use, sp.LengthUsage(legs));
  }
  EXPECT_GT(peak_use, 0.3);  // the input is violent enough to use the stroke
  const auto& c = p.counters();
  // Square steps of 8 m/s^2 on every axis at once are beyond what the plan
  // can track: solves fall back or are solved as the closest feasible
  // problem (docs/cueing-mpc.md gives the counts); the limits hold anyway.
  EXPECT_GT(c.solves_ok, c.fallbacks) << "fallbacks " << c.fallbacks << " infeasible " << c.infeasible_solves << " ok "
                                      << c.solves_ok << " max iter " << c.max_iterations;
}

// The tick allocates nothing and takes no lock.
TEST(MpcAlloc, StepAllocatesNothing) {
  if (!rt_counters::kCountsMallocAndLocks) GTEST_SKIP() << "sanitizer build";
  RegisterMpcChainType();
  washout::WashoutChain chain(config::LoadChainSpec(kConfig + "/washout/mpc.yaml"), kDt);
  ASSERT_NE(PlannerOf(chain), nullptr);
  washout::AircraftMotion m;
  for (int k = 0; k < 5; ++k) chain.Step(m);  // warm
  const long long a0 = rt_counters::t_allocs, l0 = rt_counters::t_locks;
  for (int k = 0; k < 500; ++k) {
    m.fx = 3.0 * std::sin(0.02 * k);
    m.p = 0.5 * std::cos(0.03 * k);
    const long long a = rt_counters::t_allocs;
    chain.Step(m);
    EXPECT_EQ(rt_counters::t_allocs, a) << "tick " << k;
  }
  // Violent steps on every axis: the active set changes by several rows at
  // once (ProxQP's LDLT block insertion, whose one-row update allocated in
  // Eigen's GEMV before mpc.cpp's noalias_mul_add_impl specialization).
  for (int k = 0; k < 400; ++k) {
    const double t = k * kDt;
    const double sq = std::sin(2 * M_PI * t / 1.7) > 0 ? 1.0 : -1.0;
    m.fx = 8.0 * sq;
    m.fy = -6.0 * (std::sin(2 * M_PI * t / 1.3) > 0 ? 1.0 : -1.0);
    m.p = sq;
    m.q = -0.8 * (std::sin(2 * M_PI * t / 2.3) > 0 ? 1.0 : -1.0);
    const long long a = rt_counters::t_allocs;
    chain.Step(m);
    EXPECT_EQ(rt_counters::t_allocs, a) << "violent tick " << k;
  }
  EXPECT_EQ(rt_counters::t_allocs - a0, 0);
  EXPECT_EQ(rt_counters::t_locks - l0, 0);
}

// A one-iteration cap cannot converge: every tick falls back to the shifted
// previous plan, the counter says so, the limits still hold, and the fault
// latches after fault_ticks.
TEST(MpcFallback, ShiftedPlanCountedAndFaults) {
  MpcSpec s = LoadSpec();
  MpcPlanner good(s, kDt);
  washout::AircraftMotion m;
  m.fx = 2.0;
  for (int k = 0; k < 50; ++k) good.Step(m);
  EXPECT_EQ(good.counters().fallbacks, 0u);
  EXPECT_GT(good.counters().solves_ok, 0u);
  s.max_iter = 1;
  s.eps_abs = 1e-14;
  s.fault_ticks = 20;
  MpcPlanner p(s, kDt);
  for (int k = 0; k < 300; ++k) {
    const washout::Pose q = p.Step(m);
    for (int i = 0; i < 6; ++i) ASSERT_LE(std::abs(q(i)), s.position[static_cast<size_t>(i)] + 1e-9);
  }
  EXPECT_GT(p.counters().fallbacks, 250u);
  EXPECT_TRUE(p.fault());
  EXPECT_TRUE(p.Active());
}

// The tilt-rate limit defaults below the rotation threshold of the perception
// file the cost uses: the file's 2.0 deg/s for roll and pitch, in rad/s.
TEST(MpcTiltRate, DefaultIsBelowThePerceptionFilesRotationThreshold) {
  constexpr double kTol = 1e-12;
  const double threshold = 2.0 * M_PI / 180.0;  // config/perception/*.yaml: rotation_deg_s [2.0, 2.0, 1.6]
  for (const char* perc : {"telban-cardullo-2005.yaml", "hosman-1996.yaml"}) {
    std::ifstream in(kConfig + "/washout/mpc.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("telban-cardullo-2005.yaml"), 25, perc);
    const MpcSpec s = LoadSpec(WriteChain(std::string("tilt-") + perc, text));
    const auto pm = cueing::LoadPerceptionFile(kConfig + "/perception/" + perc);
    EXPECT_NEAR(pm.rotation_threshold[0], threshold, kTol) << perc;
    EXPECT_NEAR(s.rotation_threshold, threshold, kTol) << perc;
    EXPECT_NEAR(s.tilt_rate, 0.8 * threshold, kTol) << perc;
  }
}

// The planned tilt rate never exceeds the limit, on the planner's output
// state, over violent inputs that drive the tilt against it.
TEST(MpcTiltRate, NeverExceedsTheLimitOnViolentInputs) {
  constexpr double kTolRate = 1e-5;  // rad/s: the QP's feasibility tolerance (solver.eps_abs)
  const MpcSpec s = LoadSpec();
  ASSERT_LT(s.tilt_rate, s.rotation_threshold);
  MpcPlanner p(s, kDt);
  washout::AircraftMotion m;
  Eigen::Vector2d peak = Eigen::Vector2d::Zero();
  for (int k = 0; k < 500; ++k) {
    const double t = k * kDt;
    // Sustained specific force the tilt must carry, flipping sign: roll and
    // pitch tilt both run into their rate limit.
    m.fx = 4.0 * (std::sin(2 * M_PI * t / 3.1) > 0 ? 1.0 : -1.0);
    m.fy = -4.0 * (std::sin(2 * M_PI * t / 2.3) > 0 ? 1.0 : -1.0);
    m.p = 0.6 * (std::sin(2 * M_PI * t / 1.3) > 0 ? 1.0 : -1.0);
    m.q = -0.5 * std::sin(2 * M_PI * t / 0.9);
    p.Step(m);
    const Eigen::Vector2d w = p.tilt_rate();
    ASSERT_LE(w.cwiseAbs().maxCoeff(), s.tilt_rate + kTolRate)
        << "tick " << k << " tilt rate " << w.transpose() << " fallbacks " << p.counters().fallbacks << " infeasible "
        << p.counters().infeasible_solves;
    peak = peak.cwiseMax(w.cwiseAbs());
  }
  // The limit binds on both tilt DOFs (else the check above proves nothing).
  EXPECT_GT(peak.minCoeff(), 0.95 * s.tilt_rate) << peak.transpose();
}

// A persistent fallback latches fault() at exactly fault_ticks consecutive
// fallbacks; Reset() clears it;
// the chain-level FallbackFault() says the same and allocates nothing.
TEST(MpcFallback, FaultLatchesAtExactlyFaultTicksConsecutive) {
  RegisterMpcChainType();
  washout::ChainSpec c = config::LoadChainSpec(kConfig + "/washout/mpc.yaml");
  MpcSpec s = static_cast<const MpcFactory&>(*c.stage).spec();
  EXPECT_EQ(s.fault_ticks, 50);  // the shipped file's solver.fault_ticks
  s.max_iter = 1;                // a nonzero input cannot converge in one iteration
  s.eps_abs = 1e-14;
  s.fault_ticks = 7;
  c.stage = std::make_shared<MpcFactory>(s);
  washout::WashoutChain chain(c, kDt);
  const MpcPlanner* p = PlannerOf(chain);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->fault_ticks(), 7);
  washout::AircraftMotion rest, push;
  push.fx = 2.0;
  // At rest the warm start (0) is the solution: solved, no fallback.
  for (int k = 0; k < 3; ++k) chain.Step(rest);
  ASSERT_EQ(p->counters().fallbacks, 0u);
  const long long a0 = rt_counters::t_allocs;
  int first_fault = -1;
  for (int k = 1; k <= 20; ++k) {
    chain.Step(push);
    ASSERT_EQ(p->consecutive_fallbacks(), static_cast<std::uint64_t>(k)) << "tick " << k;
    if (FallbackFault(chain) && first_fault < 0) first_fault = k;
  }
  if (rt_counters::kCountsMallocAndLocks) EXPECT_EQ(rt_counters::t_allocs - a0, 0);
  EXPECT_EQ(first_fault, 7);
  EXPECT_TRUE(p->fault());
  chain.Reset();
  EXPECT_FALSE(FallbackFault(chain));
  EXPECT_EQ(p->consecutive_fallbacks(), 0u);
  // After Reset(), fault_ticks - 1 fallbacks in a row are not a fault.
  for (int k = 0; k < 6; ++k) chain.Step(push);
  EXPECT_EQ(p->consecutive_fallbacks(), 6u);
  EXPECT_FALSE(FallbackFault(chain));
  // A classical chain never reports the MPC fault.
  washout::WashoutChain classical(config::LoadChainSpec(kConfig + "/washout/classical.yaml"), kDt);
  classical.Step(push);
  EXPECT_FALSE(FallbackFault(classical));
}

// The oracle reference: a step that arrives later in the recording. The
// oracle's plan moves before the step (within one horizon of it, never
// earlier); held and decay see nothing until it arrives.
TEST(MpcOracle, PlanMovesBeforeAStepOnlyWithTheOracle) {
  constexpr double kZero = 1e-9;   // m, rad: "not moving"
  constexpr double kMoved = 1e-4;  // m, rad: clearly moving
  constexpr int kStep = 200, kTicks = 260;
  Eigen::Matrix<double, 6, Eigen::Dynamic> rec = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, kTicks);
  for (int k = kStep; k < kTicks; ++k) rec(0, k) = 1.5;  // fx step, m/s^2
  const MpcSpec base = LoadSpec();
  auto run = [&](Reference ref, std::vector<double>* size) {
    MpcSpec s = base;
    s.reference = ref;
    s.tau_s = 0.5;
    if (ref == Reference::kOracle) {
      s.oracle = std::make_shared<const Eigen::Matrix<double, 6, Eigen::Dynamic>>(rec);
      s.oracle_dt = kDt;
    }
    MpcPlanner p(s, kDt);
    for (int k = 0; k < kTicks; ++k) {
      washout::AircraftMotion m;
      m.fx = rec(0, k);
      size->push_back(p.Step(m).cwiseAbs().maxCoeff());
    }
    return p.counters();
  };
  std::vector<double> held, decay, oracle;
  run(Reference::kHeld, &held);
  run(Reference::kDecay, &decay);
  const MpcCounters oc = run(Reference::kOracle, &oracle);
  EXPECT_EQ(oc.oracle_mismatches, 0u);
  const int T = base.steps * static_cast<int>(std::lround(base.step_s / kDt));  // horizon, ticks
  for (int k = 0; k < kStep; ++k) {
    EXPECT_LE(held[static_cast<size_t>(k)], kZero) << "held, tick " << k;
    EXPECT_LE(decay[static_cast<size_t>(k)], kZero) << "decay, tick " << k;
  }
  // Tick k sees rows k .. k + T - 1: the step (row kStep) first at k = kStep - T + 1.
  for (int k = 0; k < kStep - T + 1; ++k) EXPECT_LE(oracle[static_cast<size_t>(k)], kZero) << "oracle, tick " << k;
  EXPECT_GT(oracle[kStep - 1], kMoved);
  EXPECT_GT(held[kStep + 10], kMoved);  // held and decay do move once the step is there
  EXPECT_GT(decay[kStep + 10], kMoved);
}

// An input that is not the recording's row: the oracle does not apply there,
// the tick is counted and planned as held (the same poses as a held planner).
TEST(MpcOracle, InputNotTheRecordingFallsBackToHeldAndIsCounted) {
  constexpr double kTol = 1e-12;
  constexpr int kTicks = 60;
  MpcSpec s = LoadSpec();
  MpcPlanner held(s, kDt);
  s.reference = Reference::kOracle;
  s.oracle = std::make_shared<const Eigen::Matrix<double, 6, Eigen::Dynamic>>(
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Constant(6, kTicks, 0.7));
  s.oracle_dt = kDt;
  MpcPlanner p(s, kDt);
  washout::AircraftMotion m;
  m.fx = 0.3;  // not the recording's 0.7
  for (int k = 0; k < kTicks + 5; ++k) {
    const washout::Pose a = p.Step(m), b = held.Step(m);
    ASSERT_LE((a - b).cwiseAbs().maxCoeff(), kTol) << "tick " << k;
  }
  EXPECT_EQ(p.counters().oracle_mismatches, static_cast<std::uint64_t>(kTicks));  // past its end: not counted
  // A recording at another rate than the chain's is refused at construction.
  s.oracle_dt = 2 * kDt;
  try {
    MpcPlanner bad(s, kDt);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reference.file"), std::string::npos) << e.what();
  }
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }
class MpcBadInput : public testing::TestWithParam<BadCase> {};
TEST_P(MpcBadInput, OneLineNamingFileAndKey) {
  std::ifstream in(kConfig + "/washout/mpc.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto& c = GetParam();
  const auto pos = text.find(c.from);
  ASSERT_NE(pos, std::string::npos) << c.from;
  text.replace(pos, std::string(c.from).size(), c.to);
  const std::string f = WriteChain(c.name, text);
  RegisterMpcChainType();
  try {
    (void)config::LoadChainSpec(f);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  std::remove(f.c_str());
}
INSTANTIATE_TEST_SUITE_P(
    Cases, MpcBadInput,
    testing::Values(BadCase{"zero_horizon", "steps: 10", "steps: 0", "steps"},
                    BadCase{"long_horizon", "steps: 10", "steps: 400", "steps"},
                    BadCase{"negative_weight", "p: 2.95", "p: -2.95", "p"},
                    BadCase{"infeasible_neutral", "leg_margin: 0.12", "leg_margin: 0.7", "leg_margin"},
                    BadCase{"no_perception", "perception: ../perception/telban-cardullo-2005.yaml", "", "perception"},
                    BadCase{"unknown_key", "solver:", "solverx:", "solverx"},
                    BadCase{"tilt_rate_above_threshold", "tilt_angle: 0.3", "tilt_angle: 0.3\n  tilt_rate: 0.05",
                            "tilt_rate"},
                    BadCase{"oracle_without_file", "{mode: held}", "{mode: oracle}", "file"},
                    BadCase{"oracle_missing_file", "{mode: held}", "{mode: oracle, file: no-such.csv}", "file"},
                    BadCase{"oracle_undeclared_convention", "{mode: held}",
                            "{mode: oracle, file: " CYBERCUE_CONFIG_DIR "/tune/surge-steps.csv}", "specific_force"},
                    BadCase{"unknown_reference", "{mode: held}", "{mode: future}", "mode"},
                    BadCase{"step_not_multiple", "step_s: 0.1", "step_s: 0.0", "step_s"}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace cybercue::mpc
