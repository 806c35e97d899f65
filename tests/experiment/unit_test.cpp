// The experiment's unit and the batch's callbacks (experiment/unit.h,
// runner.h): a repetition is a pure function of its inputs, the
// analysis of written runs gives the batch's summary bit for bit, progress
// and the after-summary hook are the caller's, and .lcm host logs are read
// only through the reader the caller supplies.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/experiment/runner.h"
#include "cybercue/experiment/unit.h"
#include "cybercue/config/task_config.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDir;
using testing::WriteFile;

constexpr const char* kPlan =
    "conditions: [k1-w0.5]\nrepetitions: 2\nseed: 5\nsubjects:\n"
    "  A:\n    k1-w0.5: {K_v: 1.8, T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10.0, "
    "zeta_nm: 0.25, remnant: {K_n: 0.005, T_n: 0.2}}\n";

struct Fixture {
  Fixture() {
    WriteFile(t / "plan.yaml", kPlan);
    plan = LoadPlan(t / "plan.yaml", cfg);
    setup.cfg = &cfg;
    setup.motion = &motion;
    setup.seed = plan.seed;
    setup.repetitions = plan.repetitions;
  }
  TempDir t;
  config::TaskConfig cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  task::MotionSetup motion = config::LoadMotionSetup(cfg, "", "");
  Plan plan;
  UnitSetup setup;
};

TEST(Unit, RepetitionIsAPureFunctionOfItsInputs) {
  Fixture f;
  const Unit& u = f.plan.units.at(0);
  const Repetition a = SimulateRepetition(f.setup, u, 1), b = SimulateRepetition(f.setup, u, 1);
  EXPECT_EQ(a.seed, RunSeed(5, "A", "k1-w0.5", 1));
  ASSERT_EQ(a.rows.size(), static_cast<size_t>(f.cfg.task.ticks()));
  ASSERT_EQ(a.rows.size(), b.rows.size());
  bool same = true;
  for (size_t k = 0; k < a.rows.size(); ++k) same = same && a.rows[k].u == b.rows[k].u && a.rows[k].e == b.rows[k].e;
  EXPECT_TRUE(same);
  EXPECT_EQ(a.true_vaf, b.true_vaf);
  EXPECT_GT(a.true_vaf, 0.0);
  EXPECT_LT(a.true_vaf, 100.0);
  const Repetition c = SimulateRepetition(f.setup, u, 2);  // another remnant seed
  EXPECT_NE(c.seed, a.seed);
  EXPECT_NE(c.rows[5000].u, a.rows[5000].u);
}

TEST(Unit, AnalysisOfTheWrittenRunsIsTheBatchsSummary) {
  Fixture f;
  const Unit& u = f.plan.units.at(0);
  std::vector<std::string> files;
  std::vector<uint64_t> seeds;
  const UnitSummary s = RunUnit(f.setup, u, f.t / "unit", nullptr, &files, &seeds);
  ASSERT_EQ(files, (std::vector<std::string>{"rep1.csv", "rep2.csv"}));
  EXPECT_EQ(seeds, (std::vector<uint64_t>{RunSeed(5, "A", "k1-w0.5", 1), RunSeed(5, "A", "k1-w0.5", 2)}));
  for (const char* name :
       {"pilot.yaml", "rep1.csv", "rep2.csv", "average.csv", "ident.json", "frf.csv", "model_bode.csv"})
    EXPECT_TRUE(fs::exists(f.t / ("unit/" + std::string(name)))) << name;
  std::vector<io::RunData> runs;
  for (const auto& n : files) runs.push_back(io::ReadRunCsv(f.t / ("unit/" + n)));
  const UnitAnalysis a = AnalyzeUnit(f.setup, u, runs);
  for (size_t i = 0; i < s.values.size(); ++i) EXPECT_EQ(a.summary.values[i], s.values[i]) << kSummaryColumns[i];
  EXPECT_EQ(a.summary.model, "multimodal");
  // A truncated run is refused, naming the file.
  runs[1].t.resize(100);
  try {
    AnalyzeUnit(f.setup, u, runs);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rep2.csv: 100 samples, fewer than the 9000"), std::string::npos) << e.what();
  }
}

TEST(Batch, ProgressAndTheAfterSummaryHookAreTheCallers) {
  TempDir t;
  WriteFile(t / "plan.yaml", kPlan);
  ExperimentOptions o;
  o.plan_file = t / "plan.yaml";
  o.out_dir = t / "out";
  o.jobs = 2;
  std::vector<ProgressEvent> events;
  std::atomic<int> inside{0};
  bool overlapped = false;
  o.progress = [&](const ProgressEvent& e) {
    overlapped = overlapped || ++inside > 1;  // the library never calls two at once
    events.push_back(e);
    --inside;
  };
  int hook_calls = 0;
  o.after_summary = [&](const std::string& out) {
    ++hook_calls;
    EXPECT_TRUE(fs::exists(out + "/summary.csv"));
    EXPECT_TRUE(fs::exists(out + "/stats.json"));
    EXPECT_FALSE(fs::exists(out + "/report.md"));
    return FiguresOutcome{false, "no plots in this test"};
  };
  const auto r = RunExperiment(o);
  EXPECT_FALSE(overlapped);
  ASSERT_GE(events.size(), 4u);
  EXPECT_EQ(events.front().kind, ProgressEvent::Kind::kStart);
  EXPECT_EQ(events.front().units, 1);
  EXPECT_EQ(events.front().total_work, 2 + kIdentifyWeight);  // two runs and one identification
  EXPECT_EQ(events.back().kind, ProgressEvent::Kind::kFinish);
  EXPECT_EQ(events.back().work_done, events.back().total_work);
  int done = 0;
  for (const auto& e : events)
    if (e.kind == ProgressEvent::Kind::kUnitDone) {
      ++done;
      ASSERT_NE(e.unit, nullptr);
      EXPECT_EQ(e.unit->subject, "A");
    }
  EXPECT_EQ(done, 1);
  EXPECT_EQ(hook_calls, 1);
  EXPECT_EQ(r.figures_note, "no plots in this test");
  EXPECT_NE(ReadFile(t / "out/report.md").find("no plots in this test"), std::string::npos);
}

// The identifier's result knows how many runs the unit averaged: ident.json
// "runs" and K_n_single_run = K_n sqrt(N) (docs/identification.md), with N
// counted independently, from the run files on disk and from unit.json.
TEST(Batch, IdentifierSeesTheUnitsRunCount) {
  constexpr double kTolRel = 1e-12;  // printed at round-trip precision
  TempDir t;
  WriteFile(t / "plan.yaml",
            std::string(kPlan).replace(std::string(kPlan).find("repetitions: 2"), 14, "repetitions: 3"));
  ExperimentOptions o;
  o.plan_file = t / "plan.yaml";
  o.out_dir = t / "out";
  o.jobs = 1;
  RunExperiment(o);
  const fs::path dir = fs::path(t / "out") / "units/A/k1-w0.5";
  int on_disk = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    on_disk += n.rfind("rep", 0) == 0 && e.path().extension() == ".csv";
  }
  ASSERT_EQ(on_disk, 3);
  const YAML::Node unit = YAML::LoadFile((dir / "unit.json").string());
  EXPECT_EQ(unit["runs"].as<int>(), on_disk);
  const YAML::Node ident = YAML::LoadFile((dir / "ident.json").string());
  EXPECT_EQ(ident["runs"].as<int>(), on_disk);
  ASSERT_TRUE(ident["remnant"].IsMap());
  const double k_n = ident["remnant"]["K_n"].as<double>();
  const double single = ident["remnant"]["K_n_single_run"].as<double>();
  EXPECT_NEAR(single, k_n * std::sqrt(static_cast<double>(on_disk)), kTolRel * single);
  EXPECT_EQ(ident["washout"]["per_run"].size(), static_cast<size_t>(on_disk));
}

// .lcm runs go through ExperimentOptions::read_host_log; without one the
// plan is refused before any work.
TEST(Batch, HostLogsOnlyThroughTheCallersReader) {
  TempDir t;
  const auto sim = testing::RunCybercue("simulate --condition one-to-one --out " + t / "source.csv");
  ASSERT_EQ(sim.exit_code, 0) << sim.out;
  fs::create_directories(t / "runs/S1/one-to-one");
  WriteFile(t / "runs/S1/one-to-one/run1.lcm", "not read by the library");
  WriteFile(t / "plan.yaml", "conditions: [one-to-one]\ndata: runs\n");
  ExperimentOptions o;
  o.plan_file = t / "plan.yaml";
  o.out_dir = t / "out";
  try {
    RunExperiment(o);
    ADD_FAILURE() << "an .lcm run without a reader was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run1.lcm: an LCM host log, and no host-log reader"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(t / "out"));  // before any work
  std::vector<std::string> asked;
  o.read_host_log = [&](const std::string& path) {
    asked.push_back(fs::path(path).filename().string());
    io::RunData d = io::ReadRunCsv(t / "source.csv");
    d.name = path;
    return d;
  };
  const auto r = RunExperiment(o);
  EXPECT_EQ(asked, std::vector<std::string>{"run1.lcm"});
  ASSERT_EQ(r.units.size(), 1u);
  EXPECT_EQ(r.units[0].model, "multimodal");
}

}  // namespace
}  // namespace cybercue::experiment
