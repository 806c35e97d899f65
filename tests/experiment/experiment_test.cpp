// Acceptance of `cybercue experiment` on the shipped plan
// (config/experiments/seed-roll.yaml, the seed's difficulty: averaged-data
// VAF near 80 %), on the low-remnant plan (seed-roll-low-remnant.yaml), and
// batch mechanics on a small plan.
//
// The shipped plan runs once per build tree: its output folder lives under the
// build directory and every test process resumes it (all units up to date
// after the first), so the ~20 s of simulation and identification are paid
// once however ctest schedules the tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/experiment/report.h"
#include "cybercue/config/task_config.h"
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
const std::string kLowPlan = std::string(CYBERCUE_CONFIG_DIR) + "/experiments/seed-roll-low-remnant.yaml";
const std::vector<std::string> kConditions = {"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"};

fs::path SharedOut() { return fs::path(CYBERCUE_BIN).parent_path().parent_path() / "test-output" / "experiment"; }

// Runs (or resumes) the shipped plan; returns the output folder.
const fs::path& ShippedRun() {
  static const fs::path out = [] {
    const fs::path o = SharedOut() / "seed-roll";
    const auto r =
        RunCybercue("experiment --plan " + kPlan + " --out " + o.string() + " --jobs 2 --no-figures --progress 1");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return o;
  }();
  return out;
}

// The low-remnant plan, run (or resumed) once per build tree the same way.
const fs::path& LowRemnantRun() {
  static const fs::path out = [] {
    const fs::path o = SharedOut() / "seed-roll-low-remnant";
    const auto r =
        RunCybercue("experiment --plan " + kLowPlan + " --out " + o.string() + " --jobs 2 --no-figures --progress 0");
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
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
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
            "vaf_motion,vaf_visual_partial,vaf_motion_partial,rms_e,rms_u,flags,error,flagged");
  const auto rows = ReadSummaryCsv((out / "summary.csv").string());
  ASSERT_EQ(rows.size(), 24u);
  for (const auto& r : rows) {
    // At the seed's difficulty no fit is suspect (Quality, docs/experiment.md).
    EXPECT_FALSE(r.flagged()) << r.subject << "/" << r.condition;
    const bool motion = r.condition != "no-motion";
    EXPECT_EQ(std::isnan(r.values[3]), !motion) << "K_m of " << r.subject << "/" << r.condition;
    // The seed's Fig. 7(f): a total VAF of about 80 % for the model fitted to
    // each subject's averaged runs (75-85 % per unit).
    EXPECT_GT(r.values[7], 75.0) << "VAF of the 5-run average, " << r.subject << "/" << r.condition;
    EXPECT_LT(r.values[7], 85.0) << "VAF of the 5-run average, " << r.subject << "/" << r.condition;
    const fs::path u = out / "units" / r.subject / r.condition;
    for (const char* f :
         {"pilot.yaml", "rep1.csv", "rep5.csv", "average.csv", "ident.json", "frf.csv", "model_bode.csv", "unit.json"})
      EXPECT_TRUE(fs::exists(u / f)) << (u / f);
  }
  EXPECT_TRUE(fs::exists(out / "stats.json"));
  EXPECT_TRUE(fs::exists(out / "criterion.json"));
  const std::string report = ReadFile((out / "report.md").string());
  EXPECT_NE(report.find("| K_v (-) |"), std::string::npos);
  EXPECT_NE(report.find("Pairwise comparisons"), std::string::npos);
}

// At the seed's difficulty one run is noisy: the VAF a perfect model would
// reach on one run (1 - var(n)/var(u)) is near 45-60 % (the specification: "nearer 45 %").
TEST(ShippedPlan, SingleRunVafAtTheSeedsDifficulty) {
  double sum = 0;
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(ShippedRun() / "units"))
    if (e.path().filename() == "unit.json") {
      const double v = YAML::LoadFile(e.path().string())["true_vaf_single_run"].as<double>();
      EXPECT_GT(v, 40.0) << e.path();
      EXPECT_LT(v, 65.0) << e.path();
      sum += v;
      ++n;
    }
  ASSERT_EQ(n, 24);
  EXPECT_NEAR(sum / n, 55.0, 7.0);
}

// The seed's Fig. 7 order: K_v rises and T_L falls with motion fidelity;
// (1,0) and (1,0.5) indistinguishable; (0.5,0.5) shifted from them towards
// no motion. At this remnant level and 6 subjects the pairwise differences
// are not all significant after Bonferroni (the seed reports the ANOVA), so
// only the ANOVA and the order are required.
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
    EXPECT_LT(s["parameters"][p]["anova"]["p"].as<double>(), 0.05) << p;
    // (1,0.5) vs (1,0): not different after Bonferroni, and close.
    EXPECT_GT(Pair(s, p, "k1-w0.5", "one-to-one")["p_bonferroni"].as<double>(), 0.05) << p;
    EXPECT_LT(std::fabs(w05 - full) / std::fabs(full), 0.05) << p;
    // (0.5,0.5) shifted towards no motion: between 20 % and 80 % of the way
    // from the unity-gain conditions' mean to no motion (truth: 54 % for
    // both K_v and T_L, from the plan's means).
    const double unity = 0.5 * (w05 + full);
    const double frac = (unity - half) / (unity - nm);
    EXPECT_GT(frac, 0.2) << p;
    EXPECT_LT(frac, 0.8) << p;
  }
  // K_m exists only with motion: its ANOVA covers the three motion conditions.
  const auto km = s["parameters"]["K_m"];
  EXPECT_EQ(km["by_condition"]["no-motion"]["n"].as<int>(), 0);
  EXPECT_TRUE(km["by_condition"]["no-motion"]["mean"].IsNull());
  EXPECT_EQ(km["anova"]["conditions"].size(), 3u);
  EXPECT_EQ(km["anova"]["df1"].as<double>(), 2.0);
  EXPECT_EQ(km["anova"]["df2"].as<double>(), 10.0);
  // tau_v does not change with motion (the seed's observation, built into the plan).
  EXPECT_GT(s["parameters"]["tau_v"]["anova"]["p"].as<double>(), 0.05);
  // The partial motion VAF follows Fig. 7(f): lower for (0.5,0.5) than with K_phi = 1.
  EXPECT_LT(Mean(s, "vaf_motion_partial", "k0.5-w0.5"), Mean(s, "vaf_motion_partial", "k1-w0.5"));
  EXPECT_LT(Mean(s, "vaf_motion_partial", "k0.5-w0.5"), Mean(s, "vaf_motion_partial", "one-to-one"));
}

// The identifier's reported standard errors are honest at this remnant
// level: at least 90 % of all 108 estimates of K_v, T_L, tau_v, K_m, tau_m lie
// within 3 reported standard errors of the plan's truth (measured: all 108;
// z = error/SE has mean 0.05-0.26 and SD 0.85-1.06 per parameter,
// docs/experiment.md).
TEST(ShippedPlan, EstimatesWithinThreeStandardErrors) {
  constexpr double kSigmas = 3.0;
  constexpr double kMinFraction = 0.90;
  int total = 0, within = 0;
  for (const auto& e : fs::directory_iterator(ShippedRun() / "units"))
    for (const auto& c : fs::directory_iterator(e.path())) {
      const YAML::Node id = YAML::LoadFile((c.path() / "ident.json").string());
      const YAML::Node truth = YAML::LoadFile((c.path() / "pilot.yaml").string());
      for (const char* p : {"K_v", "T_L", "tau_v", "K_m", "tau_m"}) {
        if (id["std_errors"][p].IsNull()) continue;  // K_m, tau_m of the visual model
        const double se = id["std_errors"][p].as<double>();
        const double err = id["parameters"][p].as<double>() - truth[p].as<double>();
        ++total;
        if (std::fabs(err) < kSigmas * se)
          ++within;
        else
          std::printf("outside 3 SE: %s %s error %g = %.2f SE\n", c.path().string().c_str(), p, err, err / se);
      }
    }
  ASSERT_EQ(total, 24 * 3 + 18 * 2);
  std::printf("%d of %d estimates within 3 SE\n", within, total);
  EXPECT_GE(within, kMinFraction * total) << within << " of " << total;
}

// The low-remnant plan (single-run VAF ~80 %, averaged 95-96 %): the same
// pilots, so the trends are stronger there, and the pairwise differences
// that the seed's difficulty blurs are significant.
TEST(LowRemnantPlan, SamePilotsAndSignificantPairwiseTrends) {
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  const Plan seed = LoadPlan(kPlan, cfg), low = LoadPlan(kLowPlan, cfg);
  ASSERT_EQ(seed.units.size(), low.units.size());
  for (size_t i = 0; i < seed.units.size(); ++i) {
    const auto &a = *seed.units[i].pilot, &b = *low.units[i].pilot;
    EXPECT_EQ(a.K_v, b.K_v);
    EXPECT_EQ(a.T_L, b.T_L);
    EXPECT_EQ(a.K_m, b.K_m);
    EXPECT_EQ(a.tau_v, b.tau_v);
    EXPECT_GT(a.remnant.K_n, 2.0 * b.remnant.K_n);  // the seed's difficulty
  }
  const YAML::Node s = YAML::LoadFile((LowRemnantRun() / "stats.json").string());
  for (const std::string p : {"K_v", "T_L"}) {
    EXPECT_LT(s["parameters"][p]["anova"]["p"].as<double>(), 0.01) << p;
    EXPECT_GT(Pair(s, p, "k1-w0.5", "one-to-one")["p_bonferroni"].as<double>(), 0.05) << p;
    EXPECT_LT(Pair(s, p, "no-motion", "one-to-one")["p_bonferroni"].as<double>(), 0.05) << p;
  }
  EXPECT_LT(Pair(s, "K_v", "k0.5-w0.5", "one-to-one")["p_bonferroni"].as<double>(), 0.05);
  EXPECT_LT(Pair(s, "K_v", "k0.5-w0.5", "k1-w0.5")["p_bonferroni"].as<double>(), 0.05);
  for (const auto& r : ReadSummaryCsv((LowRemnantRun() / "summary.csv").string()))
    EXPECT_GT(r.values[7], 90.0) << r.subject << "/" << r.condition;
}

TEST(ShippedPlan, RecordedRunsGiveTheSameSummary) {
  const fs::path sim = ShippedRun();
  // A private folder: two ctest invocations on one build tree (other
  // engineers' and yours) must not remove each other's runs.
  TempDir tmp;
  const fs::path base = tmp.path();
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
                                     (c.path() / "pilot.yaml").string() + " --seed " + seed.as<std::string>() +
                                     " --out " + (dir / ("run" + std::to_string(r++) + ".csv")).string());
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
         "  A:\n    no-motion: {K_v: 1.4" +
         tail + "    one-to-one: {K_v: 1.8" + tail + "  B:\n    no-motion: {K_v: 1.5" + tail +
         "    one-to-one: {K_v: " + s2 + tail;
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

// Inside a unit: recorded runs of another washout, or truncated,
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
  EXPECT_NE(r.out.find("b.csv (K 1, omega 0.5 rad/s) were flown with different washouts"), std::string::npos) << r.out;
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
  EXPECT_NE(r.out.find("b.csv: 2000 samples, fewer than the 9000 of the experiment config's run"), std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace cybercue::experiment
