// The experiment's resume cache (experiment/cache.h): the input
// hash covers every option that can change a unit's result. Each option is
// changed on its own, and the unit is shown to be recomputed by the batch
// (an unchanged option: reused); the strict marker reader's errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/config/model_file.h"
#include "cybercue/experiment/cache.h"
#include "cybercue/experiment/runner.h"
#include "cybercue/config/task_config.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDir;
using testing::WriteFile;

// One subject, one condition (visual model: the fastest identification),
// one repetition.
constexpr const char* kPlan =
    "conditions: [no-motion]\nrepetitions: 1\nseed: 3\nsubjects:\n"
    "  A:\n    no-motion: {K_v: 1.4, T_L: 0.3, tau_v: 0.28, K_m: 0.0, tau_m: 0.18, omega_nm: 10.0, "
    "zeta_nm: 0.25, remnant: {K_n: 0.005, T_n: 0.2}}\n";

struct Mutation {
  std::string name;
  std::function<void(ident::Options&)> apply;
};
void PrintTo(const Mutation& m, std::ostream* os) { *os << m.name; }

// Every field of ident::Options, each changed to a value that still
// identifies the plan's unit.
std::vector<Mutation> OptionMutations() {
  return {
      {"model", [](ident::Options& o) { o.model = ident::ModelKind::kMultimodal; }},
      {"window_start", [](ident::Options& o) { o.window_start = 9.0; }},
      {"seed", [](ident::Options& o) { o.seed = 99; }},
      {"bounds_lo_K_v", [](ident::Options& o) { o.bounds.lo[ident::kKv] = 0.002; }},
      {"bounds_hi_omega_nm", [](ident::Options& o) { o.bounds.hi[ident::kOmegaNm] = 29.0; }},
      {"bounds_lo_zeta_nm", [](ident::Options& o) { o.bounds.lo[ident::kZetaNm] = 0.03; }},
      {"initial_state", [](ident::Options& o) { o.initial_state = ident::InitialState::kRest; }},
      {"global_search", [](ident::Options& o) { o.global_search = false; }},
      {"initial", [](ident::Options& o) { o.initial = pilot::PilotParams{}; }},
      {"initial_value",
       [](ident::Options& o) {
         o.initial = pilot::PilotParams{};
         o.initial->tau_v = 0.3;
       }},
      {"global_method", [](ident::Options& o) { o.global_method = ident::GlobalMethod::kMlslLds; }},
      {"max_global_evaluations", [](ident::Options& o) { o.max_global_evaluations = 500; }},
      {"min_window_samples", [](ident::Options& o) { o.min_window_samples = 512; }},
      {"noise_ar_order", [](ident::Options& o) { o.noise_ar_order = 0; }},
      {"run_ticks", [](ident::Options& o) { o.run_ticks = 9000; }},
      {"window_start_explicit", [](ident::Options& o) { o.window_start_explicit = true; }},
      {"min_window_seconds", [](ident::Options& o) { o.min_window_seconds = 81.92; }},
      {"min_vaf", [](ident::Options& o) { o.min_vaf = 60.0; }},
      {"target_omega",
       [](ident::Options& o) {
         o.target_omega = {0.46, 0.997};
       }},
      {"disturbance_omega",
       [](ident::Options& o) {
         o.disturbance_omega = {0.383, 0.844};
       }},
      {"structure",
       [](ident::Options& o) {
         o.structure = config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
       }},
      {"structure_bound",
       [](ident::Options& o) {
         o.structure = config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
         o.structure->params[0].hi = 19.0;
       }},
      {"general_evaluator", [](ident::Options& o) { o.general_evaluator = true; }},
  };
}

// The options the batch sets per unit (model, window start unless explicit,
// seed, the short-run rule's run length and the forcing table and its period from the
// config) cannot be changed through ExperimentOptions::identify; the others can.
bool SetPerUnit(const std::string& name) {
  return name == "model" || name == "window_start" || name == "seed" || name == "run_ticks" ||
         name == "min_window_seconds" || name == "target_omega" || name == "disturbance_omega";
}

class OptionChange : public ::testing::TestWithParam<Mutation> {};

TEST_P(OptionChange, ChangesTheIdentifierPartOfTheHash) {
  ident::Options a, b;
  GetParam().apply(b);
  EXPECT_NE(DescribeIdentifyOptions(a), DescribeIdentifyOptions(b)) << GetParam().name;
}

// The batch, shared by the tests below: run once, then copied per test.
class Batch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    WriteFile(*dir_ / "plan.yaml", kPlan);
    const auto r = RunExperiment(Options(*dir_ / "base"));
    ASSERT_EQ(r.units.size(), 1u);
    ASSERT_FALSE(r.units[0].reused);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static ExperimentOptions Options(const std::string& out) {
    ExperimentOptions o;
    o.plan_file = *dir_ / "plan.yaml";
    o.out_dir = out;
    o.jobs = 1;
    return o;
  }
  // A copy of the finished base folder, to resume.
  std::string CopyOfBase(const std::string& name) {
    const std::string out = *dir_ / name;
    fs::remove_all(out);
    fs::copy(*dir_ / "base", out, fs::copy_options::recursive);
    return out;
  }
  static std::string Marker(const std::string& out) { return out + "/units/A/no-motion/unit.json"; }
  static std::unique_ptr<TempDir> dir_;
};
std::unique_ptr<TempDir> Batch::dir_;

TEST_F(Batch, UnchangedOptionsReuseTheUnit) {
  const std::string out = CopyOfBase("same");
  const auto r = RunExperiment(Options(out));
  EXPECT_EQ(r.reused, 1);
  EXPECT_TRUE(r.units[0].reused);
  EXPECT_EQ(ReadFile(Marker(out)), ReadFile(Marker(*dir_ / "base")));
  EXPECT_EQ(ReadFile(out + "/summary.csv"), ReadFile(*dir_ / "base/summary.csv"));
}

class BatchOption : public Batch, public ::testing::WithParamInterface<Mutation> {};

TEST_P(BatchOption, ChangedOptionRecomputesTheUnit) {
  const std::string out = CopyOfBase("changed-" + GetParam().name);
  ExperimentOptions o = Options(out);
  GetParam().apply(o.identify);
  const auto r = RunExperiment(o);
  EXPECT_EQ(r.reused, 0) << GetParam().name;
  EXPECT_FALSE(r.units[0].reused) << GetParam().name;
  EXPECT_NE(ReadFile(Marker(out)).substr(0, 120), ReadFile(Marker(*dir_ / "base")).substr(0, 120))
      << "the marker's input hash changed";
  // And now that one is current: resumed with the same option, reused.
  EXPECT_EQ(RunExperiment(o).reused, 1) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(EveryIdentifierOption, OptionChange, ::testing::ValuesIn(OptionMutations()),
                         [](const auto& info) { return info.param.name; });
// The batch sets model, window start and seed per unit (from the condition,
// the config and the plan's seed): those change through the plan (below).
std::vector<Mutation> BaseOptionMutations() {
  std::vector<Mutation> m;
  for (const auto& x : OptionMutations())
    if (!SetPerUnit(x.name)) m.push_back(x);
  return m;
}

TEST_F(Batch, ChangedPlanSeedRecomputesTheUnit) {
  const std::string out = CopyOfBase("plan-seed");
  std::string plan = kPlan;
  plan.replace(plan.find("seed: 3"), 7, "seed: 4");  // remnant seeds and the identifier's seed
  WriteFile(*dir_ / "plan-seed.yaml", plan);
  ExperimentOptions o = Options(out);
  o.plan_file = *dir_ / "plan-seed.yaml";
  EXPECT_EQ(RunExperiment(o).reused, 0);
  EXPECT_NE(ReadFile(out + "/summary.csv"), ReadFile(*dir_ / "base/summary.csv"));
}

INSTANTIATE_TEST_SUITE_P(EveryIdentifierOption, BatchOption, ::testing::ValuesIn(BaseOptionMutations()),
                         [](const auto& info) { return info.param.name; });

// The plan's and the config's inputs, at the hash.
TEST(InputHash, EveryOtherInputChangesIt) {
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  TempDir t;
  WriteFile(t / "plan.yaml", kPlan);
  const Plan plan = LoadPlan(t / "plan.yaml", cfg);
  UnitSetup s;
  s.cfg = &cfg;
  s.seed = plan.seed;
  s.repetitions = plan.repetitions;
  s.config_bytes = "config bytes";
  const Unit u = plan.units.at(0);
  const uint64_t h = UnitInputHash(s, u);
  EXPECT_EQ(UnitInputHash(s, u), h);  // deterministic
  auto differs = [&](const std::function<void(UnitSetup&, Unit&)>& change, const char* what) {
    UnitSetup s2 = s;
    Unit u2 = u;
    change(s2, u2);
    EXPECT_NE(UnitInputHash(s2, u2), h) << what;
  };
  differs([](UnitSetup& x, Unit&) { x.config_bytes += " "; }, "config bytes");
  differs([](UnitSetup& x, Unit&) { x.seed = 4; }, "master seed");
  differs([](UnitSetup& x, Unit&) { x.repetitions = 2; }, "repetitions");
  differs([](UnitSetup&, Unit& v) { v.condition.K = 0.5; }, "condition K");
  differs([](UnitSetup&, Unit& v) { v.condition.omega = 0.1; }, "condition omega");
  differs([](UnitSetup&, Unit& v) { v.condition.name = "other"; }, "condition name");
  differs([](UnitSetup&, Unit& v) { v.pilot->K_v = 1.41; }, "pilot K_v");
  differs([](UnitSetup&, Unit& v) { v.pilot->remnant.K_n = 0.006; }, "pilot K_n");
  differs([](UnitSetup& x, Unit&) { x.identify.noise_ar_order = 2; }, "identifier option");
  // The plan's washouts: the chain file's bytes.
  WriteFile(t / "chain.yaml", "chain a");
  Unit wu = u;
  wu.washout_file = t / "chain.yaml";
  const uint64_t hw = UnitInputHash(s, wu);
  EXPECT_NE(hw, h) << "a washouts entry";
  WriteFile(t / "chain.yaml", "chain b");
  EXPECT_NE(UnitInputHash(s, wu), hw) << "washout file bytes";
  // Recorded runs: the name and the bytes of every file.
  WriteFile(t / "r1.csv", "a");
  WriteFile(t / "r2.csv", "a");
  Unit rec = u;
  rec.pilot.reset();
  rec.files = {t / "r1.csv"};
  const uint64_t hr = UnitInputHash(s, rec);
  rec.files = {t / "r2.csv"};
  EXPECT_NE(UnitInputHash(s, rec), hr) << "file name";
  WriteFile(t / "r2.csv", "b");
  rec.files = {t / "r1.csv"};
  EXPECT_EQ(UnitInputHash(s, rec), hr);
  WriteFile(t / "r1.csv", "b");
  EXPECT_NE(UnitInputHash(s, rec), hr) << "file bytes";
}

// The marker: written, read back; strict when current; stale otherwise.
TEST(Marker, RoundTripAndStrictErrors) {
  TempDir t;
  const std::string m = t / "unit.json";
  Unit u;
  u.subject = "A";
  u.condition.name = "no-motion";
  UnitSummary s;
  s.model = "visual";
  s.runs = 2;
  for (size_t i = 0; i < s.values.size(); ++i) s.values[i] = 0.1 * static_cast<double>(i) + 1.0 / 3.0;
  s.values[3] = std::numeric_limits<double>::quiet_NaN();  // K_m of the visual model
  s.true_vaf_single_run = 55.5;
  WriteUnitMarker(m, 0x1234, u, s, {"rep1.csv", "rep2.csv"}, {18099667071573002031ull, 2}, 7);
  const auto back = LoadFinishedUnit(m, 0x1234);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(back->reused);
  EXPECT_EQ(back->model, "visual");
  EXPECT_EQ(back->runs, 2);
  EXPECT_EQ(back->true_vaf_single_run, 55.5);
  for (size_t i = 0; i < s.values.size(); ++i)
    if (i == 3)
      EXPECT_TRUE(std::isnan(back->values[i]));
    else
      EXPECT_EQ(back->values[i], s.values[i]) << i;
  // Stale: another hash, another format, not YAML, missing.
  EXPECT_FALSE(LoadFinishedUnit(m, 0x1235).has_value());
  const std::string text = ReadFile(m);
  WriteFile(m, std::string(text).replace(text.find(kUnitFormat), std::string(kUnitFormat).size(),
                                         "cybercue-experiment-unit 3"));
  EXPECT_FALSE(LoadFinishedUnit(m, 0x1234).has_value());
  WriteFile(m, "{garbage");
  EXPECT_FALSE(LoadFinishedUnit(m, 0x1234).has_value());
  EXPECT_FALSE(LoadFinishedUnit(t / "none.json", 0x1234).has_value());
  // Current format and hash, but not as written: one line naming file and key.
  auto expect_error = [&](const std::string& bad, const std::string& key) {
    WriteFile(m, bad);
    try {
      LoadFinishedUnit(m, 0x1234);
      ADD_FAILURE() << "accepted " << key;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_EQ(msg.rfind(m + ":", 0), 0u) << msg;
      EXPECT_NE(msg.find("key '" + key + "'"), std::string::npos) << msg;
    }
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string x = text;
    const auto p = x.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return x.replace(p, from.size(), to);
  };
  expect_error(with("\"runs\": 2,", "\"runs\": 2, \"extra\": 1,"), "extra");
  expect_error(with("\"model\": \"visual\"", "\"model\": \"vestibular\""), "model");
  expect_error(with("\"runs\": 2", "\"runs\": \"two\""), "runs");
  expect_error(with("\"tau_v\":", "\"tau_x\":"), "summary.tau_x");
  expect_error(with("\"identify_seed\": 7", "\"identify_seed\": -7"), "identify_seed");
}

}  // namespace
}  // namespace cybercue::experiment
