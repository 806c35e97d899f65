// The plan's keys are declared once (experiment::PlanSchema): the table in
// docs/experiment.md is exactly the schema's; every key of the shipped plans
// (which load), and of a plan that uses every feature, is declared (and the
// check finds one that is not); LoadPlan applies each
// typed field's declared default and range (a value just outside a declared
// bound fails naming that key), and `repetitions` is required with simulated
// subjects only.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "common/doc_table.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/mpc/mpc.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

const std::string kConfig = CYBERCUE_CONFIG_DIR;
const std::string kDoc = kConfig + "/../docs/experiment.md";

TEST(PlanSchema, DocsTableIsTheSchemas) {
  cybercue::testing::ExpectDocBlock(
      kDoc, "<!-- plan keys: generated from experiment::PlanSchema(); checked by plan_schema_test -->\n",
      "<!-- end of plan keys -->", PlanSchema().MarkdownTable());
}

// A declared key's segments ("conditions[]", "display", "gain"); a segment
// "<name>" stands for any key of a map keyed by names.
std::vector<std::string> Segments(const std::string& key) {
  std::vector<std::string> s;
  size_t from = 0;
  for (size_t dot; (dot = key.find('.', from)) != std::string::npos; from = dot + 1)
    s.push_back(key.substr(from, dot - from));
  s.push_back(key.substr(from));
  return s;
}

// Whether the key path `at` is a declared key or lies below one (the keys of
// a declared block, e.g. a pilot's or a controlled element's, are its format's).
bool Covered(const std::vector<std::string>& at) {
  for (const auto& f : PlanSchema().Fields()) {
    const std::vector<std::string> d = Segments(f.key);
    if (d.size() > at.size()) continue;
    bool match = true;
    for (size_t i = 0; i < d.size() && match; ++i) match = d[i] == at[i] || (d[i].front() == '<' && d[i].back() == '>');
    if (match) return true;
  }
  return false;
}

// Walks a plan's YAML: each value (a scalar, a list of scalars, or a map
// nobody declares) must be covered; a list's maps are keyed as `key[]`.
void ExpectDeclared(const YAML::Node& n, std::vector<std::string> at, const std::string& file) {
  if (!at.empty() && Covered(at) && !n.IsSequence()) return;
  if (n.IsMap()) {
    for (const auto& kv : n) {
      at.push_back(kv.first.as<std::string>());
      ExpectDeclared(kv.second, at, file);
      at.pop_back();
    }
    return;
  }
  std::string path;
  for (const auto& s : at) path += (path.empty() ? "" : ".") + s;
  if (n.IsSequence()) {
    for (const auto& e : n) {
      if (!e.IsMap()) {
        EXPECT_TRUE(Covered(at)) << file << ": key '" << path << "' is not declared";
        continue;
      }
      std::vector<std::string> element = at;
      element.back() += "[]";
      ExpectDeclared(e, element, file);
    }
    return;
  }
  ADD_FAILURE() << file << ": key '" << path << "' is not declared";
}

TEST(PlanSchema, AnUndeclaredKeyIsFound) {
  EXPECT_NONFATAL_FAILURE(ExpectDeclared(YAML::Load("repetiton: 3\n"), {}, "t"), "key 'repetiton' is not declared");
  EXPECT_NONFATAL_FAILURE(ExpectDeclared(YAML::Load("conditions: [a, {name: c, display: {mode: 1}}]\n"), {}, "t"),
                          "key 'conditions[].display.mode' is not declared");
  EXPECT_NONFATAL_FAILURE(ExpectDeclared(YAML::Load("washouts: {c: {x: 1}}\nsubjects: {S1: 2}\n"), {}, "t"),
                          "key 'subjects.S1' is not declared");
}

TEST(PlanSchema, EveryKeyOfTheShippedPlansIsDeclaredAndTheyLoad) {
  mpc::RegisterMpcChainType();  // seed-roll-mpc.yaml flies a type: mpc chain, as the cybercue command loads it
  int plans = 0;
  for (const auto& e : fs::directory_iterator(kConfig + "/experiments")) {
    if (e.path().extension() != ".yaml") continue;
    ++plans;
    ExpectDeclared(YAML::LoadFile(e.path().string()), {}, e.path().string());
    EXPECT_NO_THROW((void)LoadPlan(e.path().string(), config::LoadTaskConfig(config::DefaultTaskFile()))) << e.path();
  }
  EXPECT_GE(plans, 1);
}

// Simulated subjects, every key a plan can give them.
const char* kPilot =
    "{K_v: 1.8, T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10.0, zeta_nm: 0.25, "
    "remnant: {K_n: 0.005, T_n: 0.2}}";

std::string Simulated() {
  return "conditions:\n"
         "  - no-motion\n"
         "  - {name: c, washout: k1-w0.5, controlled_element: {num: [2], den: [1, 0]}, display: {gain: 2},\n"
         "     forcing: {base_period_s: 81.92, target: {n: [6, 13], amplitude_deg: [1, 0.5], phase_rad: [0, 1]},\n"
         "               disturbance: {n: [5, 11], amplitude_deg: [1, 0.5], phase_rad: [1, 0]}}}\n"
         "repetitions: 2\n"
         "seed: 7\n"
         "subjects:\n"
         "  S1:\n"
         "    no-motion: " +
         std::string(kPilot) +
         "\n"
         "    c: {model: " +
         kConfig +
         "/models/lead-lag.yaml, K_v: 4, T_L: 0.3, T_I: 2.5, tau_v: 0.25, K_m: 0, tau_m: 0.18, omega_nm: 10, "
         "zeta_nm: 0.3, remnant: {K_n: 0.006, T_n: 0.2}}\n"
         "washouts: {c: " +
         kConfig + "/washout/classical.yaml}\n";
}

Plan Load(const TempDir& t, const std::string& text) {
  WriteFile(t / "plan.yaml", text);
  return LoadPlan(t / "plan.yaml", config::LoadTaskConfig(config::DefaultTaskFile()));
}

TEST(PlanSchema, EveryKeyOfAFullPlanIsDeclared) {
  TempDir t;
  const Plan p = Load(t, Simulated());  // loads: the plan is valid
  EXPECT_EQ(p.units.size(), 2u);
  ExpectDeclared(YAML::LoadFile(t / "plan.yaml"), {}, "the full simulated plan");
  fs::create_directories(t / "runs/P1/no-motion");
  WriteFile(t / "runs/P1/no-motion/r1.csv", "t\n");
  const Plan r = Load(t, "conditions: [no-motion]\nrepetitions: 1\nseed: 3\ndata: runs\n");
  EXPECT_TRUE(r.recorded);
  ExpectDeclared(YAML::LoadFile(t / "plan.yaml"), {}, "the recorded plan");
}

TEST(PlanSchema, DeclaredDefaultsAreApplied) {
  TempDir t;
  const Plan p = Load(t,
                      "conditions: [no-motion, {name: c, washout: k1-w0.5, display: {}}]\nrepetitions: 1\n"
                      "subjects:\n  S1: {no-motion: " +
                          std::string(kPilot) + ", c: " + kPilot + "}\n");
  EXPECT_EQ(p.seed, 1u);
  ASSERT_TRUE(p.settings.count("c"));
  EXPECT_TRUE(p.settings.at("c")->display);
  EXPECT_EQ(p.settings.at("c")->display_gain, 1.0);
  for (const auto& f : PlanSchema().Fields()) {
    if (f.key == "seed") EXPECT_EQ(f.def, "1");
    if (f.key == "conditions[].display.gain") EXPECT_EQ(f.def, "1");
  }
  EXPECT_EQ(Load(t, Simulated()).settings.at("c")->display_gain, 2.0);
  EXPECT_EQ(Load(t, Simulated()).seed, 7u);
}

TEST(PlanSchema, RepetitionsAreRequiredWithSubjectsOnly) {
  TempDir t;
  try {
    (void)Load(t, "conditions: [no-motion]\nsubjects:\n  S1: {no-motion: " + std::string(kPilot) + "}\n");
    FAIL() << "accepted simulated subjects without repetitions";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'repetitions': missing required key"), std::string::npos) << e.what();
  }
  fs::create_directories(t / "runs/P1/no-motion");
  WriteFile(t / "runs/P1/no-motion/r1.csv", "t\n");
  WriteFile(t / "runs/P1/no-motion/r2.csv", "t\n");
  EXPECT_EQ(Load(t, "conditions: [no-motion]\ndata: runs\n").repetitions, 0);  // not fixed
}

// A typed field set just below its declared lower bound is refused, naming
// the key (for a condition's, the element's key path).
struct Bound {
  std::string key, from, to, named;
};
void PrintTo(const Bound& b, std::ostream* os) { *os << b.to; }

class OutOfBound : public ::testing::TestWithParam<Bound> {};

TEST_P(OutOfBound, IsRefusedNamingTheKey) {
  const Bound b = GetParam();
  std::string text = Simulated();
  const size_t at = text.find(b.from);
  ASSERT_NE(at, std::string::npos) << b.from;
  text.replace(at, b.from.size(), b.to);
  bool declared = false;
  for (const auto& f : PlanSchema().Fields()) declared = declared || f.key == b.key;
  EXPECT_TRUE(declared) << b.key;
  TempDir t;
  try {
    (void)Load(t, text);
    FAIL() << b.key << ": " << b.to << " accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key '" + b.named + "'"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Plan, OutOfBound,
                         ::testing::Values(Bound{"repetitions", "repetitions: 2", "repetitions: 0", "repetitions"},
                                           Bound{"repetitions", "repetitions: 2", "repetitions: 1001", "repetitions"},
                                           Bound{"seed", "seed: 7", "seed: -1", "seed"},
                                           Bound{"conditions[].display.gain", "gain: 2", "gain: 0",
                                                 "conditions[1].display.gain"}),
                         [](const auto& i) {
                           std::string n;  // "repetitions_0", "gain_0": the value set, as a test name
                           for (char c : i.param.to) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n + "_" + std::to_string(i.index);
                         });

}  // namespace
}  // namespace cybercue::experiment
