// `cybercue tune` end to end on a small spec (the seed's Eq. (1) on the
// half-stroke platform): the files it writes, the washout it writes flown by
// `simulate` (limiter idle in the closed loop) and measured by `omct` (its
// roll point at 1 rad/s is the Eq. (1) Schroeder point of the written K and
// omega), the behavioural check (`cybercue experiment` on the written plan
// with a simulated subject: it completes and identifies the pilot it flew),
// and a bad spec (one line, exit 1, nothing written).
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/cueing/tune.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/washout/chain.h"

namespace cybercue::cueing {
namespace {

namespace fs = std::filesystem;
using testing::RunCybercue;

constexpr double kSchroederTol = 3e-5;  // relative: sin(w dt)/(w dt) of the simulator cue (omct_test's bound)
// deg: omct's 30 s settle leaves a little of the transient of a break
// frequency near 0.05 rad/s (time constant 20 s) in its fit window; measured
// 0.0027 deg here, against 0.001 deg for the seed's conditions.
constexpr double kPhaseTolDeg = 0.01;
// The identified pilot against the one simulated (2 runs averaged, remnant
// on): within these of the true parameters (docs/experiment.md reports
// single-unit errors of a few percent for this pilot).
constexpr double kGainRelTol = 0.15;
// K_m less tightly: with the tuned K ~ 0.26 the platform moves a quarter of
// the roll, so the motion channel carries little of u (measured 0.82 K_m here).
constexpr double kMotionGainRelTol = 0.3;
constexpr double kDelayTol = 0.03;  // s
constexpr double kMinVaf = 80.0;    // %

std::string Cfg(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

// A CSV with text cells (io::ReadCsv is numeric only): header and rows.
std::vector<std::vector<std::string>> ReadTextCsv(const std::string& file) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(testing::ReadFile(file));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}
double Cell(const std::vector<std::vector<std::string>>& t, size_t row, const std::string& col) {
  for (size_t i = 0; i < t[0].size(); ++i)
    if (t[0][i] == col) return std::stod(t[row][i]);
  ADD_FAILURE() << "no column " << col;
  return NAN;
}

std::string SmallSpec() {
  return "platform: " + Cfg("platform/simona-half-stroke.yaml") + "\nchain: " + Cfg("washout/eq1-k1-w0.5.yaml") +
         "\nparameters:\n"
         "  - {path: 'roll-eq1.blocks[0].k', min: 0.1, max: 1.0}\n"
         "  - {path: 'roll-eq1.blocks[0].omega', min: 0.05, max: 4.0, log: true}\n"
         "motion:\n"
         "  closed_loop:\n    - {condition: one-to-one, runs: 1, seed: 3}\n"
         "  aircraft: [" +
         Cfg("tune/bank-to-bank.csv") +
         "]\n"
         "search: {global_evals: 40, local_evals: 15, pareto_points: 3, pareto_min_stroke: 0.3}\n"
         "check: {repetitions: 2}\n";
}

class TuneCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    testing::WriteFile(*dir_ / "spec.yaml", SmallSpec());
    result_ = new testing::CommandResult(
        RunCybercue("tune --spec " + (*dir_ / "spec.yaml") + " --out " + (*dir_ / "out") + " --no-plots --jobs 2"));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static std::string Out(const std::string& f) { return *dir_ / ("out/" + f); }
  static testing::TempDir* dir_;
  static testing::CommandResult* result_;
};
testing::TempDir* TuneCli::dir_ = nullptr;
testing::CommandResult* TuneCli::result_ = nullptr;

TEST_F(TuneCli, WritesEveryOutput) {
  ASSERT_EQ(result_->exit_code, 0) << result_->out;
  for (const char* f :
       {"washout.yaml", "pareto.csv", "tune.json", "report.md", "experiment/plan.yaml", "experiment/config.yaml"})
    EXPECT_TRUE(fs::is_regular_file(Out(f))) << f;
  const auto csv = ReadTextCsv(Out("pareto.csv"));
  ASSERT_EQ(csv.size(), 4u);  // header + 3 budgets
  for (size_t r = 1; r < csv.size(); ++r) {
    EXPECT_EQ(csv[r].size(), csv[0].size());
    EXPECT_LE(Cell(csv, r, "stroke_used"), Cell(csv, r, "budget"));
    EXPECT_EQ(Cell(csv, r, "on_front"), 1.0);
    const double k = Cell(csv, r, "roll-eq1.blocks[0].k"), w = Cell(csv, r, "roll-eq1.blocks[0].omega");
    EXPECT_NEAR(Cell(csv, r, "p_gain"), k / std::sqrt(1 + w * w), 1e-12);  // Eq. (1) at 1 rad/s
  }
  const std::string report = testing::ReadFile(Out("report.md"));
  EXPECT_NE(report.find("cybercue experiment --plan"), std::string::npos);
  EXPECT_NE(report.find("## Pareto front"), std::string::npos);
  EXPECT_LE(testing::CountLines(report), 60);  // one page
}

// The written chain is an Eq. (1) condition; simulate flies it (closed loop,
// the half-stroke platform) with the limiter idle, and omct measures its
// Schroeder point.
TEST_F(TuneCli, WashoutIsAcceptedBySimulateAndOmct) {
  ASSERT_EQ(result_->exit_code, 0) << result_->out;
  const auto chain = config::LoadChainSpec(Out("washout.yaml"));
  washout::Condition c;
  ASSERT_TRUE(AsEq1Condition(chain, &c));
  EXPECT_NE(testing::ReadFile(Out("experiment/plan.yaml")).find("conditions: [" + c.name + "]"), std::string::npos);

  const auto sim =
      RunCybercue("simulate --condition " + c.name + " --platform " + Cfg("platform/simona-half-stroke.yaml") +
                  " --washout " + Out("washout.yaml") + " --seed 3 --out " + Out("run.csv"));
  ASSERT_EQ(sim.exit_code, 0) << sim.out;
  const auto run = io::ReadRunCsv(Out("run.csv"));
  double limited = 0;
  for (double v : run.table.Column("limited")) limited += v;
  EXPECT_EQ(limited, 0.0);

  const auto om = RunCybercue("omct --platform " + Cfg("platform/simona-half-stroke.yaml") + " --washout " +
                              Out("washout.yaml") + " --no-actuator --no-plots --out " + Out("omct"));
  ASSERT_EQ(om.exit_code, 0) << om.out;
  std::istringstream in(testing::ReadFile(Out("omct/omct.csv")));
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    if (line.rfind("roll,p,p_sim,1,", 0) != 0) continue;
    double gain = 0, phase = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "roll,p,p_sim,1,%lf,%lf", &gain, &phase), 2) << line;
    const double g = c.K / std::sqrt(1 + c.omega * c.omega), ph = std::atan(c.omega) * 180.0 / M_PI;
    EXPECT_NEAR(gain / g, 1.0, kSchroederTol) << line;
    EXPECT_NEAR(phase, ph, kPhaseTolDeg) << line;
    found = true;
  }
  EXPECT_TRUE(found);
}

// The behavioural check the report announces: the plan runs as written.
TEST_F(TuneCli, TunedWashoutFliesInCybercueExperiment) {
  ASSERT_EQ(result_->exit_code, 0) << result_->out;
  const auto r =
      RunCybercue("experiment --plan " + Out("experiment/plan.yaml") + " --config " + Out("experiment/config.yaml") +
                  " --out " + Out("experiment/out") + " --no-figures --progress 0 --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto sum = ReadTextCsv(Out("experiment/out/summary.csv"));
  ASSERT_EQ(sum.size(), 2u);
  const auto truth = config::LoadPilotFile(Cfg("pilots/motion.yaml"));
  EXPECT_NEAR(Cell(sum, 1, "K_v") / truth.K_v, 1.0, kGainRelTol);
  EXPECT_NEAR(Cell(sum, 1, "K_m") / truth.K_m, 1.0, kMotionGainRelTol);
  EXPECT_NEAR(Cell(sum, 1, "tau_v"), truth.tau_v, kDelayTol);
  EXPECT_NEAR(Cell(sum, 1, "tau_m"), truth.tau_m, kDelayTol);
  EXPECT_GT(Cell(sum, 1, "vaf_total"), kMinVaf);
}

// A classical chain is not an Eq. (1) condition: the plan flies it in
// one-to-one through its `washouts` key, `cybercue experiment` runs that plan
// (the behavioural check), and simulate flies the chain too.
TEST(TuneCliClassical, PlanFliesTheChainInCybercueExperiment) {
  testing::TempDir t;
  std::string csv = "t,fx,fy,fz,p,q,r\n";
  for (int k = 0; k <= 500; ++k)
    csv += std::to_string(k * 0.01) + ",0.5,0,0," + std::to_string(0.1 * std::sin(k * 0.02)) + ",0,0\n";
  testing::WriteFile(t / "m.csv", csv);
  testing::WriteFile(t / "spec.yaml", "platform: " + Cfg("platform/simona-half-stroke.yaml") +
                                          "\nchain: " + Cfg("washout/classical.yaml") +
                                          "\nparameters:\n  - {path: scale.p, min: 0.2, max: 1}\n"
                                          "motion: {aircraft: [m.csv]}\n"
                                          "search: {global_evals: 15, local_evals: 5, pareto_points: 2}\n");
  const auto r = RunCybercue("tune --spec " + (t / "spec.yaml") + " --out " + (t / "out") + " --no-plots --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string report = testing::ReadFile(t / "out/report.md");
  EXPECT_NE(report.find("not an Eq. (1) condition"), std::string::npos);
  EXPECT_NE(report.find("cybercue experiment --plan"), std::string::npos);
  EXPECT_NE(report.find("cybercue simulate --condition"), std::string::npos);
  const std::string plan = testing::ReadFile(t / "out/experiment/plan.yaml");
  EXPECT_NE(plan.find("washouts: {one-to-one: "), std::string::npos) << plan;

  const auto e = RunCybercue("experiment --plan " + (t / "out/experiment/plan.yaml") + " --config " +
                             (t / "out/experiment/config.yaml") + " --out " + (t / "out/experiment/out") +
                             " --no-figures --progress 0 --jobs 2");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const auto sum = ReadTextCsv(t / "out/experiment/out/summary.csv");
  ASSERT_EQ(sum.size(), 2u);
  EXPECT_GT(Cell(sum, 1, "vaf_total"), kMinVaf);
  // The experiment flew the tuned chain, not one-to-one's Eq. (1) (which
  // gives phi_w = phi): replaying the experiment run's stick through
  // `replay --washout washout.yaml` reproduces its phi_w, and phi_w is far
  // from phi.
  const std::string run = t / "out/experiment/out/units/S1/one-to-one/rep1.csv";
  const io::CsvTable flown = io::ReadCsv(run);
  std::string stick = "t,u\n";
  char buf[64];
  for (size_t k = 0; k < flown.rows(); ++k) {
    stick.append(buf, static_cast<size_t>(io::FormatDouble(buf, sizeof buf, flown.Column("t")[k])));
    stick += ',';
    stick.append(buf, static_cast<size_t>(io::FormatDouble(buf, sizeof buf, flown.Column("u")[k])));
    stick += '\n';
  }
  testing::WriteFile(t / "stick.csv", stick);
  const auto rp = RunCybercue("replay --condition one-to-one --platform " + Cfg("platform/simona-half-stroke.yaml") +
                              " --washout " + (t / "out/washout.yaml") + " --stick " + (t / "stick.csv") + " --out " +
                              (t / "replayed.csv"));
  ASSERT_EQ(rp.exit_code, 0) << rp.out;
  const io::CsvTable replayed = io::ReadCsv(t / "replayed.csv");
  ASSERT_EQ(replayed.rows(), flown.rows());
  constexpr double kReplayTolDeg = 1e-6;  // u read back from degrees: last-bit differences only
  double max_dev = 0, max_phi = 0;
  for (size_t k = 0; k < flown.rows(); ++k) {
    ASSERT_NEAR(replayed.Column("phi_w")[k], flown.Column("phi_w")[k], kReplayTolDeg) << k;
    max_dev = std::max(max_dev, std::abs(flown.Column("phi_w")[k] - flown.Column("phi")[k]));
    max_phi = std::max(max_phi, std::abs(flown.Column("phi")[k]));
  }
  EXPECT_GT(max_dev, 0.1 * max_phi);  // not the one-to-one Eq. (1) chain
}

TEST(TuneCliBad, OneLineExitOneNothingWritten) {
  testing::TempDir t;
  std::string spec = SmallSpec();
  spec.replace(spec.find("min: 0.1, max: 1.0"), 18, "min: 1.5, max: 1.0");
  testing::WriteFile(t / "bad.yaml", spec);
  const auto r = RunCybercue("tune --spec " + (t / "bad.yaml") + " --out " + (t / "out"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("parameters[0].min"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(t / "out"));
}

}  // namespace
}  // namespace cybercue::cueing
