// The tune spec's keys are declared once (cueing::TuneSpecSchema): the table
// in docs/cueing-design.md is exactly the schema's, every key a shipped spec
// uses is declared, and LoadTuneSpec applies the declared defaults of the
// constraints, search and check maps when a spec leaves them out.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "common/cli.h"
#include "common/doc_table.h"
#include "cybercue/cueing/tune.h"
#include "cybercue/io/yaml_reader.h"

namespace cybercue::cueing {
namespace {

const std::string kConfig = CYBERCUE_CONFIG_DIR;
const std::string kDoc = kConfig + "/../docs/cueing-design.md";

TEST(TuneSpecSchema, DocsTableIsTheSchemas) {
  cybercue::testing::ExpectDocBlock(
      kDoc, "<!-- tune spec keys: generated from cueing::TuneSpecSchema(); checked by tune_schema_test -->\n",
      "<!-- end of tune spec keys -->", TuneSpecSchema().MarkdownTable());
}

// Every key path of a YAML node ("a.b", "a[].b" inside lists of maps).
void Paths(const YAML::Node& n, const std::string& prefix, std::set<std::string>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = prefix + kv.first.as<std::string>();
      if (!kv.second.IsMap() && !(kv.second.IsSequence() && kv.second.size() > 0 && kv.second[0].IsMap()))
        out->insert(k);
      Paths(kv.second, k + ".", out);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n)
      if (e.IsMap()) Paths(e, prefix.substr(0, prefix.size() - 1) + "[].", out);
  }
}

TEST(TuneSpecSchema, EveryKeyOfTheShippedSpecsIsDeclared) {
  std::set<std::string> declared;
  for (const auto& f : TuneSpecSchema().Fields()) declared.insert(f.key);
  int specs = 0;
  for (const auto& e : std::filesystem::directory_iterator(kConfig + "/tune")) {
    if (e.path().extension() != ".yaml") continue;
    const YAML::Node root = YAML::LoadFile(e.path().string());
    if (!root.IsMap() || !root["chain"]) continue;  // not a tune spec (a target file, ...)
    ++specs;
    std::set<std::string> used;
    Paths(root, "", &used);
    for (const auto& k : used) EXPECT_TRUE(declared.count(k)) << e.path() << ": key '" << k << "' is not declared";
  }
  EXPECT_GE(specs, 1);
}

TEST(TuneSpecSchema, DeclaredDefaultsAreAppliedWhenTheMapsAreLeftOut) {
  cybercue::testing::TempDir t;
  cybercue::testing::WriteFile(t / "s.yaml", "chain: " + kConfig +
                                                 "/washout/classical.yaml\n"
                                                 "parameters: [{path: 'roll.blocks[0].k', min: 0.1, max: 1.0}]\n"
                                                 "motion: {aircraft: [" +
                                                 kConfig + "/tune/bank-to-bank.csv]}\n");
  const TuneSpec s = LoadTuneSpec(t / "s.yaml");
  for (const auto& f : TuneSpecSchema().Fields()) {
    if (f.key == "constraints.stroke_margin") EXPECT_EQ(std::stod(f.def), s.stroke_margin);
    if (f.key == "search.global_evals") EXPECT_EQ(std::stoi(f.def), s.search.global_evals);
    if (f.key == "search.local_evals") EXPECT_EQ(std::stoi(f.def), s.search.local_evals);
    if (f.key == "search.pareto_points") EXPECT_EQ(std::stoi(f.def), s.search.pareto_points);
    if (f.key == "search.pareto_min_stroke") EXPECT_EQ(std::stod(f.def), s.search.pareto_min_stroke);
    if (f.key == "check.repetitions") EXPECT_EQ(std::stoi(f.def), s.check_repetitions);
  }
  // And the struct's own initialisers (written apart from the schema) agree.
  const TuneSpec d;
  EXPECT_EQ(s.stroke_margin, d.stroke_margin);
  EXPECT_EQ(s.search.global_evals, d.search.global_evals);
  EXPECT_EQ(s.search.local_evals, d.search.local_evals);
  EXPECT_EQ(s.search.pareto_points, d.search.pareto_points);
  EXPECT_EQ(s.search.pareto_min_stroke, d.search.pareto_min_stroke);
  EXPECT_EQ(s.check_repetitions, d.check_repetitions);
}

}  // namespace
}  // namespace cybercue::cueing
