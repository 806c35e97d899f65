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
    EXPECT_LE((got - want).norm(), kTol * std::max(1.0, want.norm())) << "tick " << k << "\n" << got.transpose()
                                                                         << "\n" << want.transpose();
  }
  // And the surge step is cued (positive surge or pitch tilt).
  EXPECT_GT(p.perceived_sim()(0), 0.0);
}

// Violent inputs: every tick, exact IK legs within range and every limit held.
TEST(MpcConstraints, HoldEveryTickOnViolentInputs) {
  constexpr double kTolPos = 1e-6;  // m, rad: the QP's feasibility tolerance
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
      ASSERT_LE(std::abs(q(i)), s.position[static_cast<size_t>(i)] + kTolPos) << "tick " << k << " dof " << i << " fallbacks " << p.counters().fallbacks;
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
                    BadCase{"negative_weight", "p: 10.0", "p: -10.0", "p"},
                    BadCase{"infeasible_neutral", "leg_margin: 0.12", "leg_margin: 0.7", "leg_margin"},
                    BadCase{"no_perception", "perception: ../perception/telban-cardullo-2005.yaml", "",
                            "perception"},
                    BadCase{"unknown_key", "solver:", "solverx:", "solverx"},
                    BadCase{"step_not_multiple", "step_s: 0.1", "step_s: 0.0", "step_s"}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace cybercue::mpc
