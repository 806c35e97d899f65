// Acceptance of `cybercue experiment` on the shipped plan
// (config/experiments/seed-roll.yaml) and batch mechanics on a small plan.
//
// The shipped plan runs once per build tree: its output folder lives under the
// build directory and every test process resumes it (all units up to date
// after the first), so the ~20 s of simulation and identification are paid
// once however ctest schedules the tests.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/experiment/report.h"
#include "cybercue/io/experiment_config.h"
#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/signal/lti.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

const std::string kPlan = std::string(CYBERCUE_CONFIG_DIR) + "/experiments/seed-roll.yaml";
const std::vector<std::string> kConditions = {"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"};

fs::path SharedOut() { return fs::path(CYBERCUE_BIN).parent_path().parent_path() / "test-output" / "experiment"; }

// Runs (or resumes) the shipped plan; returns the output folder.
const fs::path& ShippedRun() {
  static const fs::path out = [] {
    const fs::path o = SharedOut() / "seed-roll";
    const auto r = RunCybercue("experiment --plan " + kPlan + " --out " + o.string() +
                               " --jobs 2 --no-figures --progress 1");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return o;
  }();
  return out;
}

YAML::Node Stats() { return YAML::LoadFile((ShippedRun() / "stats.json").string()); }

double Mean(const YAML::Node& s, const std::string& p, const std::string& c) {
  return s["parameters"][p]["by_condition"][c]["mean"].as<double>();
}

YAML::Node Pair(const YAML::Node& s, const std::string& p, const std::string& a, const std::string& b) {
  for (const auto& q : s["parameters"][p]["pairwise"])
    if (q["a"].as<std::string>() == a && q["b"].as<std::string>() == b) return q;
  ADD_FAILURE() << "no pair " << a << " " << b << " for " << p;
  return {};
}

TEST(ShippedPlan, EveryClosedLoopIsStable) {
  const auto cfg = io::LoadExperimentConfig(io::DefaultExperimentFile());
  const Plan plan = LoadPlan(kPlan, cfg);
  ASSERT_EQ(plan.units.size(), 24u);
  EXPECT_EQ(plan.repetitions, 5);
  const auto hc = signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain);
  pilot::LoopOptions opt;
  opt.hold_dt = cfg.task.dt;
  for (const auto& u : plan.units) {
    const auto f = pilot::AnalyzeLoop(*u.pilot, hc, u.condition, opt);
    EXPECT_TRUE(f.stable) << u.subject << "/" << u.condition.name;
    EXPECT_GT(f.disturbance.phase_margin_deg, 15.0) << u.subject << "/" << u.condition.name;
  }
}

TEST(ShippedPlan, OutputsAndIntermediateFiles) {
  const fs::path out = ShippedRun();
  const std::string summary = ReadFile((out / "summary.csv").string());
  EXPECT_EQ(summary.substr(0, summary.find('\n')),
            "subject,condition,K_v,T_L,tau_v,K_m,tau_m,omega_nm,zeta_nm,vaf_total,vaf_visual,"
            "vaf_motion,vaf_visual_partial,vaf_motion_partial,rms_e,rms_u");
  const auto rows = ReadSummaryCsv((out / "summary.csv").string());
  ASSERT_EQ(rows.size(), 24u);
  for (const auto& r : rows) {
    const bool motion = r.condition != "no-motion";
    EXPECT_EQ(std::isnan(r.values[3]), !motion) << "K_m of " << r.subject << "/" << r.condition;
    EXPECT_GT(r.values[7], 85.0) << "VAF of the 5-run average, " << r.subject << "/" << r.condition;
    const fs::path u = out / "units" / r.subject / r.condition;
    for (const char* f : {"pilot.yaml", "rep1.csv", "rep5.csv", "average.csv", "ident.json", "frf.csv",
                          "model_bode.csv", "unit.json"})
      EXPECT_TRUE(fs::exists(u / f)) << (u / f);
  }
  EXPECT_TRUE(fs::exists(out / "stats.json"));
  EXPECT_TRUE(fs::exists(out / "criterion.json"));
  const std::string report = ReadFile((out / "report.md").string());
  EXPECT_NE(report.find("| K_v (-) |"), std::string::npos);
  EXPECT_NE(report.find("Pairwise comparisons"), std::string::npos);
}

TEST(ShippedPlan, SingleRunVafNear80Percent) {
  double sum = 0;
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(ShippedRun() / "units"))
    if (e.path().filename() == "unit.json") {
      const double v = YAML::LoadFile(e.path().string())["true_vaf_single_run"].as<double>();
      EXPECT_GT(v, 70.0) << e.path();
      EXPECT_LT(v, 92.0) << e.path();
      sum += v;
      ++n;
    }
  ASSERT_EQ(n, 24);
  EXPECT_NEAR(sum / n, 80.0, 5.0);
}

// The seed's Fig. 7 order: K_v rises and T_L falls with motion fidelity;
// (1,0) and (1,0.5) indistinguishable; (0.5,0.5) between them and no motion.
TEST(ShippedPlan, TrendsReproduceFig7) {
  const YAML::Node s = Stats();
  for (const std::string p : {"K_v", "T_L"}) {
    const double sign = p == "K_v" ? 1.0 : -1.0;  // K_v rises, T_L falls
    const double nm = sign * Mean(s, p, "no-motion"), half = sign * Mean(s, p, "k0.5-w0.5");
    const double w05 = sign * Mean(s, p, "k1-w0.5"), full = sign * Mean(s, p, "one-to-one");
    EXPECT_LT(nm, half) << p;
    EXPECT_LT(half, std::min(w05, full)) << p;
    EXPECT_LT(nm, std::min(w05, full)) << p;
    // Across conditions: significant.
    EXPECT_LT(s["parameters"][p]["anova"]["p"].as<double>(), 0.01) << p;
    // (1,0.5) vs (1,0): not different after Bonferroni.
    EXPECT_GT(Pair(s, p, "k1-w0.5", "one-to-one")["p_bonferroni"].as<double>(), 0.05) << p;
    EXPECT_LT(std::fabs(w05 - full) / std::fabs(full), 0.05) << p;
    // Full motion differs from no motion.
    EXPECT_LT(Pair(s, p, "no-motion", "one-to-one")["p_bonferroni"].as<double>(), 0.05) << p;
  }
  // K_v of (0.5,0.5) also differs from both unity-gain conditions.
  EXPECT_LT(Pair(s, "K_v", "k0.5-w0.5", "one-to-one")["p_bonferroni"].as<double>(), 0.05);
  EXPECT_LT(Pair(s, "K_v", "k0.5-w0.5", "k1-w0.5")["p_bonferroni"].as<double>(), 0.05);
  // K_m exists only with motion: its ANOVA covers the three motion conditions.
  const auto km = s["parameters"]["K_m"];
  EXPECT_EQ(km["by_condition"]["no-motion"]["n"].as<int>(), 0);
  EXPECT_TRUE(km["by_condition"]["no-motion"]["mean"].IsNull());
  EXPECT_EQ(km["anova"]["conditions"].size(), 3u);
  EXPECT_EQ(km["anova"]["df1"].as<double>(), 2.0);
  EXPECT_EQ(km["anova"]["df2"].as<double>(), 10.0);
  // tau_v does not change with motion (the seed's observation, built into the plan).
  EXPECT_GT(s["parameters"]["tau_v"]["anova"]["p"].as<double>(), 0.05);
}

TEST(ShippedPlan, RecordedRunsGiveTheSameSummary) {
  const fs::path sim = ShippedRun();
  const fs::path base = SharedOut() / "recorded";
  fs::remove_all(base);
  const fs::path data = base / "runs";
  // Write every run with `cybercue simulate`, from the pilot file and remnant
  // seeds the simulated path recorded.
  for (const auto& e : fs::directory_iterator(sim / "units"))
    for (const auto& c : fs::directory_iterator(e.path())) {
      const YAML::Node u = YAML::LoadFile((c.path() / "unit.json").string());
      const fs::path dir = data / e.path().filename() / c.path().filename();
      fs::create_directories(dir);
      int r = 1;
      for (const auto& seed : u["remnant_seeds"]) {
        const auto res = RunCybercue("simulate --condition " + c.path().filename().string() + " --pilot " +
                                     (c.path() / "pilot.yaml").string() + " --seed " +
                                     seed.as<std::string>() + " --out " +
                                     (dir / ("run" + std::to_string(r++) + ".csv")).string());
        ASSERT_EQ(res.exit_code, 0) << res.out;
      }
    }
  const std::string plan = (base / "recorded.yaml").string();
  WriteFile(plan, "conditions: [no-motion, k0.5-w0.5, k1-w0.5, one-to-one]\nrepetitions: 5\nseed: 1\ndata: runs\n");
  const auto r = RunCybercue("experiment --plan " + plan + " --out " + (base / "out").string() +
                             " --jobs 2 --no-figures --progress 0");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(ReadFile((base / "out/summary.csv").string()), ReadFile((sim / "summary.csv").string()));
  fs::remove_all(base);
}

TEST(ShippedPlan, ResumeSkipsFinishedUnits) {
  ShippedRun();
  const auto r = RunCybercue("experiment --plan " + kPlan + " --out " + (SharedOut() / "seed-roll").string() +
                             " --jobs 2 --no-figures --progress 1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("24 units (24 up to date, reused)"), std::string::npos) << r.out;
}

// ----------------------------------------------------------------- small plan

std::string SmallPlan(double kv_s2) {
  char s2[64];
  std::snprintf(s2, sizeof s2, "%.3f", kv_s2);
  const std::string tail =
      ", T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10.0, zeta_nm: 0.25, "
      "remnant: {K_n: 0.005, T_n: 0.2}}\n";
  return "conditions: [no-motion, one-to-one]\nrepetitions: 2\nseed: 7\nsubjects:\n"
         "  A:\n    no-motion: {K_v: 1.4" + tail + "    one-to-one: {K_v: 1.8" + tail +
         "  B:\n    no-motion: {K_v: 1.5" + tail + "    one-to-one: {K_v: " + s2 + tail;
}

TEST(Batch, ResumeDetectsStaleUnitsAndForceRedoes) {
  TempDir t;
  const std::string plan = t / "plan.yaml", out = t / "out";
  WriteFile(plan, SmallPlan(1.9));
  auto run = [&](const std::string& extra) {
    const auto r = RunCybercue("experiment --plan " + plan + " --out " + out + " --no-figures --progress 1 " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return r.out;
  };
  const std::string first = run("--jobs 2");
  EXPECT_NE(first.find("4 units (0 up to date"), std::string::npos) << first;
  EXPECT_NE(first.find("experiment: 1/4 "), std::string::npos) << first;  // plain progress lines
  const std::string summary = ReadFile(out + "/summary.csv");
  EXPECT_NE(run("--jobs 2").find("4 units (4 up to date"), std::string::npos);
  // One subject/condition changes: only that unit is redone.
  WriteFile(plan, SmallPlan(1.7));
  EXPECT_NE(run("--jobs 2").find("4 units (3 up to date"), std::string::npos);
  EXPECT_NE(ReadFile(out + "/summary.csv"), summary);
  // --force redoes everything; --jobs does not change a single bit.
  WriteFile(plan, SmallPlan(1.9));
  EXPECT_NE(run("--jobs 1 --force").find("4 units (0 up to date"), std::string::npos);
  EXPECT_EQ(ReadFile(out + "/summary.csv"), summary);
  // An interrupted unit (no unit.json) is redone; a corrupt marker too.
  fs::remove(out + "/units/A/no-motion/unit.json");
  WriteFile(out + "/units/B/no-motion/unit.json", "{garbage");
  EXPECT_NE(run("--jobs 2").find("4 units (2 up to date"), std::string::npos);
  EXPECT_EQ(ReadFile(out + "/summary.csv"), summary);
}

// Issue 12, inside a unit: recorded runs of another washout, or truncated,
// are refused with one line naming the files, before anything is identified.
class RecordedUnitChecks : public ::testing::Test {
 protected:
  void Simulate(const std::string& condition, const std::string& file) {
    fs::create_directories(fs::path(file).parent_path());
    const auto r = RunCybercue("simulate --condition " + condition + " --out " + file);
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  testing::CommandResult Experiment() {
    const std::string plan = t_ / "plan.yaml";
    WriteFile(plan, "conditions: [one-to-one]\ndata: runs\n");
    return RunCybercue("experiment --plan " + plan + " --out " + (t_ / "out") + " --no-figures --progress 0");
  }
  std::string Unit() { return t_ / "runs/S1/one-to-one"; }
  TempDir t_;
};

TEST_F(RecordedUnitChecks, MixedWashoutsRefused) {
  Simulate("one-to-one", Unit() + "/a.csv");
  Simulate("k1-w0.5", Unit() + "/b.csv");
  const auto r = Experiment();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("a.csv (K 1, omega 0 rad/s) and "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b.csv (K 1, omega 0.5 rad/s) were flown with different washouts"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(t_ / "out/units/S1/one-to-one/ident.json"));
}

TEST_F(RecordedUnitChecks, TruncatedRunRefused) {
  Simulate("one-to-one", Unit() + "/a.csv");
  // b.csv: the first 20 s of a run (header + 2000 rows).
  const std::string full = ReadFile(Unit() + "/a.csv");
  size_t pos = 0;
  for (int i = 0; i < 2001; ++i) pos = full.find('\n', pos) + 1;
  WriteFile(Unit() + "/b.csv", full.substr(0, pos));
  const auto r = Experiment();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("b.csv: 2000 samples, fewer than the 9000 of the experiment config's run"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace cybercue::experiment
