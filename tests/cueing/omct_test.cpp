// The OMCT runner (cueing/omct.h) and `cybercue omct`: where no limit acts,
// the simulated complete chain (washout, limiter, IK, actuator model, FK,
// simulator cue) equals the chain's analytic frequency response within
// 0.1 dB and 0.5 deg; the roll test at 1 rad/s on the seed's conditions is
// Schroeder's point times the actuator's response (exactly the point without
// it); limited points are marked; bad test files get one-line errors.
#include "cybercue/cueing/omct.h"

#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "common/json_number.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/platform/platform_config.h"

namespace cybercue::washout {
// gtest prints the condition's name (not its bytes) in its logs.
static void PrintTo(const Condition& c, std::ostream* os) { *os << c.name; }
}  // namespace cybercue::washout

namespace cybercue::cueing {
namespace {

constexpr double kDbTol = 0.1;     // dB, the required bound
constexpr double kPhaseTol = 0.5;  // deg, the required bound
constexpr double kDeg = 180.0 / std::numbers::pi;

std::string Cfg(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }
platform::PlatformConfig Simona() { return config::LoadPlatformConfig(Cfg("platform/simona.yaml")); }

double Db(Complex got, Complex want) { return 20 * std::log10(std::abs(got) / std::abs(want)); }
double PhaseDiffDeg(Complex got, Complex want) { return std::arg(got / want) * kDeg; }

struct ChainCase {
  const char* name;
  const char* washout;  // file under config/, or a condition name
  bool actuator;
  int min_compared;  // points with a non-zero analytic response (not vacuous)
};
void PrintTo(const ChainCase& c, std::ostream* os) { *os << c.name; }

washout::ChainSpec ChainOf(const ChainCase& c) {
  const std::string w = c.washout;
  if (w.find(".yaml") != std::string::npos) return config::LoadChainSpec(Cfg(w));
  washout::Condition cond;
  EXPECT_TRUE(washout::ParseConditionName(w, &cond));
  return washout::Eq1ChainSpec(cond);
}

class OmctAnalyticTest : public ::testing::TestWithParam<ChainCase> {};

TEST_P(OmctAnalyticTest, IdlePointsEqualTheAnalyticResponse) {
  const auto c = GetParam();
  const auto def = LoadOmctDefinition(DefaultOmctFile());
  ASSERT_EQ(def.tests.size(), 10u);
  ASSERT_EQ(def.frequencies.size(), 12u);
  const auto chain = ChainOf(c);
  const auto points = RunOmct(def, chain, Simona(), c.actuator);
  int compared = 0;
  double worst_db = 0, worst_deg = 0;
  for (const auto& p : points) {
    if (p.limited) continue;
    // Outputs the chain does not move at all (e.g. heave -> q_sim) have no
    // phase: the simulation must then be ~0 too.
    if (std::abs(p.analytic) < 1e-9) {
      EXPECT_LT(p.gain, 1e-6) << p.test << " " << SimOutputName(p.output) << " " << p.omega;
      continue;
    }
    ++compared;
    const double db = Db(p.response, p.analytic), deg = PhaseDiffDeg(p.response, p.analytic);
    worst_db = std::max(worst_db, std::abs(db));
    worst_deg = std::max(worst_deg, std::abs(deg));
    EXPECT_LE(std::abs(db), kDbTol) << p.test << " " << SimOutputName(p.output) << " w=" << p.omega;
    EXPECT_LE(std::abs(deg), kPhaseTol) << p.test << " " << SimOutputName(p.output) << " w=" << p.omega;
  }
  RecordProperty("compared", compared);
  RecordProperty("worst_db", std::to_string(worst_db));
  RecordProperty("worst_deg", std::to_string(worst_deg));
  std::printf("%s: %d points compared, worst %.4f dB, %.4f deg\n", c.name, compared, worst_db, worst_deg);
  EXPECT_GE(compared, c.min_compared);
}

INSTANTIATE_TEST_SUITE_P(Chains, OmctAnalyticTest,
                         ::testing::Values(ChainCase{"classical_actuator", "washout/classical.yaml", true, 150},
                                           ChainCase{"classical_setpoints", "washout/classical.yaml", false, 150},
                                           ChainCase{"eq1_k1_w05_actuator", "k1-w0.5", true, 30}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(OmctAnalyticTest, YawByHand) {
  // Independent of linear_response.cpp: r_sim / r = 0.6 s/(s + 0.5) A(s) for
  // the classical yaw channel, A(s) = wn^2 e^{-s tau}/(s^2 + 2 zeta wn s + wn^2).
  const auto cfg = Simona();
  const auto chain = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  const double wn = 2 * std::numbers::pi * cfg.motion_model.bandwidth_hz;
  for (double w : {0.3, 3.0}) {
    const auto run = RunSine(chain, cfg, true, Channel::kR, 0.0872665, w, 30.0, 5.0);
    ASSERT_FALSE(run.limited);
    const Complex s(0, w);
    const Complex want = 0.6 * s / (s + 0.5) * wn * wn * std::exp(-s * cfg.motion_model.delay_s) /
                         (s * s + 2 * cfg.motion_model.damping * wn * s + wn * wn);
    EXPECT_LE(std::abs(Db(run.response[5], want)), kDbTol) << w;
    EXPECT_LE(std::abs(PhaseDiffDeg(run.response[5], want)), kPhaseTol) << w;
  }
}

class SchroederPointTest : public ::testing::TestWithParam<washout::Condition> {};

// The central difference of the cue's rates, sin(w dt)/(w dt) at 1 rad/s,
// is the only difference from Schroeder's closed form: 1.7e-5 (plus the
// actuator's first-order-hold discretisation when it is on).
constexpr double kSchroederGainRel = 3e-5;
constexpr double kSchroederPhaseDeg = 1e-3;

TEST_P(SchroederPointTest, RollAtOneRadPerSecondIsTheSchroederPoint) {
  const auto cond = GetParam();
  const auto crit = config::LoadSchroederCriterion(Cfg("criteria/schroeder-roll.yaml"));
  const auto pt = fidelity::Evaluate(crit, cond);
  const auto cfg = Simona();
  const auto chain = washout::Eq1ChainSpec(cond);
  const double wn = 2 * std::numbers::pi * cfg.motion_model.bandwidth_hz;
  const Complex s(0, 1.0);
  const Complex act =
      wn * wn * std::exp(-s * cfg.motion_model.delay_s) / (s * s + 2 * cfg.motion_model.damping * wn * s + wn * wn);
  const Complex point = std::polar(pt.gain, pt.phase_deg / kDeg);
  for (bool actuator : {false, true}) {
    const auto run = RunSine(chain, cfg, actuator, Channel::kP, 0.0872665, 1.0, 30.0, 5.0);
    ASSERT_FALSE(run.limited) << cond.name;
    const Complex got = run.response[3];
    const Complex want = actuator ? point * act : point;
    if (pt.gain == 0.0) {
      EXPECT_LT(std::abs(got), 1e-12) << cond.name;
      continue;
    }
    EXPECT_NEAR(std::abs(got) / std::abs(want), 1.0, kSchroederGainRel) << cond.name;
    EXPECT_NEAR(PhaseDiffDeg(got, want), 0.0, kSchroederPhaseDeg) << cond.name;
  }
}

INSTANTIATE_TEST_SUITE_P(SeedConditions, SchroederPointTest, ::testing::ValuesIn(washout::SeedConditions()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(OmctLimitTest, ALargeInputIsMarkedLimited) {
  // One-to-one roll at 0.1 rad/s with 5 deg/s is a 50 deg roll: the limiter
  // must act and the point must say so.
  washout::Condition c{"one-to-one", 1.0, 0.0};
  const auto run = RunSine(washout::Eq1ChainSpec(c), Simona(), true, Channel::kP, 0.0872665, 0.1, 30.0, 5.0);
  EXPECT_TRUE(run.limited);
  EXPECT_GT(run.platform_limited_ticks, 0);
  // ... and it is why the point is not the linear response (so the mark matters).
  const auto simona = Simona();
  const auto lin = LinearCueResponse(washout::Eq1ChainSpec(c), &simona.motion_model, Channel::kP, 0.1);
  EXPECT_GT(std::abs(Db(run.response[3], lin[3])), 1.0);
  // The classical chain's tilt rate limit (3 deg/s) on a large surge input.
  const auto chain = config::LoadChainSpec(Cfg("washout/classical.yaml"));
  const auto r2 = RunSine(chain, Simona(), false, Channel::kFx, 3.0, 1.0, 30.0, 5.0);
  EXPECT_TRUE(r2.limited);
  EXPECT_GT(r2.washout_limited_ticks, 0);
}

TEST(SineFitTest, RecoversAmplitudeAndPhaseOverAnyWindow) {
  // y = 2 cos(w t - 0.7) + 0.3 over 1.37 cycles: c = 2 e^{-0.7 j}.
  const double w = 1.3;
  std::vector<double> t, y;
  for (int k = 0; k < 662; ++k) {
    t.push_back(k * 0.01);
    y.push_back(2 * std::cos(w * k * 0.01 - 0.7) + 0.3);
  }
  const Complex c = SineFit(t, y, w);
  EXPECT_NEAR(std::abs(c), 2.0, 1e-10);
  EXPECT_NEAR(std::arg(c), -0.7, 1e-10);
}

// --- the CLI ---

using cybercue::testing::JsonNumber;
using cybercue::testing::ReadFile;
using cybercue::testing::RunCybercue;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

TEST(OmctCliTest, WritesCsvAndJsonWithTheIssueColumns) {
  TempDir d;
  const auto r = RunCybercue("omct --washout " + Cfg("washout/classical.yaml") + " --no-plots --out " + (d / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string csv = ReadFile(d / "o/omct.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "test,input,output,omega,gain,phase_deg,limited");
  int rows = 0;
  for (char ch : csv) rows += ch == '\n';
  EXPECT_EQ(rows, 1 + 10 * 12 + 4 * 12);  // main outputs plus 4 tests with one cross output
  EXPECT_NE(csv.find("\nroll,p,p_sim,1,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(d / "o/omct.json"));
  EXPECT_NE(ReadFile(d / "o/omct.json").find("\"analytic_gain\""), std::string::npos);
}

TEST(OmctCliTest, RollAtOneRadPerSecondEqualsCybercueCriterion) {
  // `cybercue criterion --json` against `cybercue omct` with a one-point
  // roll test, per seed condition, with and without the actuator model.
  TempDir d;
  WriteFile(d / "roll1.yaml",
            "frequencies: [1.0]\ntests:\n  - {name: roll, input: p, output: p_sim, amplitude: 0.0872665}\n");
  const auto crit = RunCybercue("criterion --json");
  ASSERT_EQ(crit.exit_code, 0) << crit.out;
  const auto cfg = Simona();
  const double wn = 2 * std::numbers::pi * cfg.motion_model.bandwidth_hz;
  const Complex s(0, 1.0);
  const Complex act =
      wn * wn * std::exp(-s * cfg.motion_model.delay_s) / (s * s + 2 * cfg.motion_model.damping * wn * s + wn * wn);
  for (const char* name : {"k0.5-w0.5", "k1-w0.5", "one-to-one"}) {
    const size_t at = crit.out.find(std::string("\"name\": \"") + name + "\"");
    ASSERT_NE(at, std::string::npos) << name;
    const Complex point = std::polar(JsonNumber(crit.out, "gain", at), JsonNumber(crit.out, "phase_deg", at) / kDeg);
    for (bool actuator : {false, true}) {
      const std::string out = d / (std::string(name) + (actuator ? "-a" : "-n"));
      const auto r = RunCybercue(std::string("omct --washout ") + name + " --tests " + (d / "roll1.yaml") +
                                 " --no-plots --out " + out + (actuator ? "" : " --no-actuator"));
      ASSERT_EQ(r.exit_code, 0) << r.out;
      const std::string csv = ReadFile(out + "/omct.csv");
      const size_t row = csv.find("\nroll,p,p_sim,1,");
      ASSERT_NE(row, std::string::npos) << csv;
      const std::string cells = csv.substr(row + std::string("\nroll,p,p_sim,1,").size());
      const double gain = std::stod(cells);
      const double phase = std::stod(cells.substr(cells.find(',') + 1));
      EXPECT_EQ(cells.substr(cells.find('\n') - 1, 1), "0") << "limited: " << name;
      const Complex want = actuator ? point * act : point;
      EXPECT_NEAR(gain / std::abs(want), 1.0, kSchroederGainRel) << name << " actuator " << actuator;
      EXPECT_NEAR(phase - std::arg(want) * kDeg, 0.0, kSchroederPhaseDeg) << name << " actuator " << actuator;
    }
  }
}

TEST(OmctCliTest, ConditionFilesEqualConditionNames) {
  // config/washout/eq1-<condition>.yaml and the condition name give the same CSV.
  TempDir d;
  WriteFile(d / "roll.yaml",
            "frequencies: [0.5, 1.0, 4.0]\ntests:\n  - {name: roll, input: p, output: p_sim, cross: [f_y_sim], "
            "amplitude: 0.0872665}\n");
  for (const char* name : {"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"}) {
    const std::string a = d / (std::string(name) + "-file"), b = d / (std::string(name) + "-name");
    const auto ra = RunCybercue("omct --washout " + Cfg("washout/eq1-" + std::string(name) + ".yaml") + " --tests " +
                                (d / "roll.yaml") + " --no-plots --out " + a);
    const auto rb =
        RunCybercue(std::string("omct --washout ") + name + " --tests " + (d / "roll.yaml") + " --no-plots --out " + b);
    ASSERT_EQ(ra.exit_code, 0) << ra.out;
    ASSERT_EQ(rb.exit_code, 0) << rb.out;
    EXPECT_EQ(ReadFile(a + "/omct.csv"), ReadFile(b + "/omct.csv")) << name;
  }
}

struct BadFile {
  const char* name;
  const char* text;
  const char* key;  // must appear in the error
};
void PrintTo(const BadFile& c, std::ostream* os) { *os << c.name; }

class OmctBadInputTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(OmctBadInputTest, OneLineNamingFileAndKeyNothingWritten) {
  const auto b = GetParam();
  TempDir d;
  WriteFile(d / "bad.yaml", b.text);
  const auto r = RunCybercue("omct --washout k1-w0.5 --no-plots --tests " + (d / "bad.yaml") + " --out " + (d / "o"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(b.key), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(std::filesystem::exists(d / "o"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, OmctBadInputTest,
    ::testing::Values(
        BadFile{"unknown_input",
                "frequencies: [1.0]\ntests:\n  - {name: a, input: pdot, output: p_sim, amplitude: 0.1}\n",
                "tests[0].input"},
        BadFile{"unknown_output",
                "frequencies: [1.0]\ntests:\n  - {name: a, input: p, output: p_simm, amplitude: 0.1}\n",
                "tests[0].output"},
        BadFile{"unknown_cross",
                "frequencies: [1.0]\ntests:\n  - {name: a, input: p, output: p_sim, cross: [x], amplitude: 0.1}\n",
                "tests[0].cross"},
        BadFile{"zero_frequency",
                "frequencies: [1.0, 0.0]\ntests:\n  - {name: a, input: p, output: p_sim, amplitude: 0.1}\n",
                "frequencies"},
        BadFile{"negative_frequency",
                "frequencies: [-1.0]\ntests:\n  - {name: a, input: p, output: p_sim, amplitude: 0.1}\n", "frequencies"},
        BadFile{"infinite_amplitude",
                "frequencies: [1.0]\ntests:\n  - {name: a, input: p, output: p_sim, amplitude: .inf}\n",
                "tests[0].amplitude"},
        BadFile{"nan_amplitude",
                "frequencies: [1.0]\ntests:\n  - {name: a, input: p, output: p_sim, amplitude: .nan}\n",
                "tests[0].amplitude"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cybercue::cueing
