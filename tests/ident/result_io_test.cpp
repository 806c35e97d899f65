// The one strict reader of identifier results (ident/result_io.h):
// a result written by ToJson reads back bit for bit; every malformed result
// is one line naming the file and the key; `cybercue frf --pilot` uses it.
#include <gtest/gtest.h>

#include <string>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/config/model_file.h"
#include "cybercue/ident/result_io.h"

namespace cybercue::ident {
namespace {

Result SomeResult(ModelKind kind) {
  Result r;
  r.model = kind;
  r.params.K_v = 1.7258123456789;
  r.params.T_L = 0.19758;
  r.params.tau_v = 0.28492;
  r.params.K_m = kind == ModelKind::kVisual ? 0.0 : 1.7792;
  r.params.tau_m = kind == ModelKind::kVisual ? 0.0 : 0.18454;
  r.params.omega_nm = 10.058;
  r.params.zeta_nm = 0.20473;
  r.std_errors.fill(0.01);
  r.runs = 1;
  r.samples = 8192;
  return r;
}

TEST(ResultFile, ToJsonReadsBackBitForBit) {
  for (ModelKind k : {ModelKind::kMultimodal, ModelKind::kVisual}) {
    const Result r = SomeResult(k);
    const ResultFile f = ParseResultText(ToJson(r), "r.json");
    EXPECT_EQ(f.model, k);
    EXPECT_EQ(ToArray(f.params), ToArray(r.params));
    EXPECT_EQ(f.params.remnant.K_n, 0.0);  // the remnant is off
  }
}

TEST(ResultFile, QualityReadsBack) {
  Result r = SomeResult(ModelKind::kMultimodal);
  r.quality.at_bound = {"K_m"};
  r.quality.near_bound = {"T_L", "zeta_nm"};
  r.quality.nonfinite_se = {"tau_m"};
  r.quality.low_vaf = true;
  r.quality.min_vaf = 62.5;
  const ResultFile f = ParseResultText(ToJson(r), "r.json");
  ASSERT_TRUE(f.quality.has_value());
  EXPECT_EQ(f.quality->at_bound, r.quality.at_bound);
  EXPECT_EQ(f.quality->near_bound, r.quality.near_bound);
  EXPECT_EQ(f.quality->nonfinite_se, r.quality.nonfinite_se);
  EXPECT_TRUE(f.quality->low_vaf);
  EXPECT_EQ(f.quality->min_vaf, 62.5);
  EXPECT_TRUE(f.quality->flagged());
  // Not flagged: empty lists, and `flagged` false.
  const ResultFile g = ParseResultText(ToJson(SomeResult(ModelKind::kVisual)), "r.json");
  ASSERT_TRUE(g.quality.has_value());
  EXPECT_FALSE(g.quality->flagged());
  // A result written before the flags existed has none (and still loads).
  const std::string old = ToJson(SomeResult(ModelKind::kVisual));
  const auto p = old.find(",\n \"quality\"");
  ASSERT_NE(p, std::string::npos);
  EXPECT_FALSE(ParseResultText(old.substr(0, p) + "}\n", "r.json").quality.has_value());
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

// A structure's result (lead-lag.yaml) carries flags by the structure's own
// names (T_I); they read back, and a name outside the structure is refused.
TEST(ResultFile, StructureQualityReadsBackByTheStructuresNames) {
  Result r = SomeResult(ModelKind::kMultimodal);
  Result::StructureEstimate s;
  s.model = config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
  for (const auto& p : s.model.params) s.values.push_back(p.start);
  s.std_errors.assign(s.values.size(), 0.01);
  s.std_errors_white = s.std_errors;
  r.structure = s;
  r.quality.at_bound = {"T_I"};
  r.quality.near_bound = {"tau_m"};
  const std::string json = ToJson(r);
  const ResultFile f = ParseResultText(json, "ll.json");
  ASSERT_TRUE(f.structure.has_value());
  ASSERT_TRUE(f.quality.has_value());
  EXPECT_EQ(f.quality->at_bound, std::vector<std::string>{"T_I"});
  EXPECT_EQ(f.quality->near_bound, std::vector<std::string>{"tau_m"});
  EXPECT_TRUE(f.quality->flagged());
  try {
    ParseResultText(Replace(json, "\"at_bound\": [\"T_I\"], \"near_bound\"", "\"at_bound\": [\"T_X\"], \"near_bound\""),
                    "ll.json");
    ADD_FAILURE() << "accepted a flag on a parameter the structure does not have";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'quality.at_bound': unknown parameter 'T_X'"), std::string::npos)
        << e.what();
  }
}

// One line naming the label and the key.
void ExpectError(const std::string& text, const std::string& key, const std::string& problem) {
  try {
    ParseResultText(text, "bad.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind("bad.json:", 0), 0u) << m;
    if (!key.empty()) {
      EXPECT_NE(m.find("key '" + key + "'"), std::string::npos) << m;
    }
    EXPECT_NE(m.find(problem), std::string::npos) << m;
  }
}

TEST(ResultFile, MalformedResultsAreOneLineNamingTheKey) {
  const std::string good = ToJson(SomeResult(ModelKind::kMultimodal));
  ExpectError("K_v: 1.5\nT_L: 0.4\n", "parameters", "not a `cybercue identify --out` result");
  ExpectError("t,ft,fd\n0,1,2\n", "", "mapping");
  ExpectError(Replace(good, "\"K_m\": 1.7792", "\"K_x\": 1.7792"), "parameters.K_x", "unknown key");
  ExpectError(Replace(good, "\"tau_v\": 0.28492", "\"tau_v\": 5"), "parameters.tau_v", "outside");
  ExpectError(Replace(good, "\"zeta_nm\": 0.20473", "\"zeta_nm\": \"low\""), "parameters.zeta_nm", "number");
  ExpectError(Replace(good, "\"model\": \"multimodal\"", "\"model\": \"vestibular\""), "model",
              "expected multimodal or visual");
  ExpectError(Replace(good, "\"omega_nm\": 10.058", "\"omega_nm\": null"), "parameters.omega_nm", "");
  ExpectError("{\"model\": \"visual\", \"parameters\": {\"K_v\": 1}", "", "");  // not YAML
  // The quality flags, strictly.
  ExpectError(Replace(good, "\"near_bound\": []", "\"near_bound\": [\"K_x\"]"), "quality.near_bound",
              "unknown parameter 'K_x'");
  ExpectError(Replace(good, "\"low_vaf\": false", "\"low_vaf\": false, \"vaf\": 3"), "quality.vaf", "unknown key");
  ExpectError(Replace(good, ", \"min_vaf\": 50", ""), "quality.min_vaf", "missing");
  ExpectError(Replace(good, "\"min_vaf\": 50", "\"min_vaf\": 150"), "quality.min_vaf", "outside");
  ExpectError(Replace(good, "\"at_bound\": [], \"near_bound\"", "\"at_bound\": [\"K_v\"], \"near_bound\""),
              "quality.flagged", "is false but the flags say flagged");
}

TEST(ResultFile, FrfPilotRefusesAMalformedResultInOneLine) {
  testing::TempDir d;
  ASSERT_EQ(testing::RunCybercue("simulate --condition k1-w0.5 --remnant off --out " + d / "run.csv").exit_code, 0);
  testing::WriteFile(d / "bad.json", Replace(ToJson(SomeResult(ModelKind::kMultimodal)), "\"T_L\"", "\"T_l\""));
  const auto r = testing::RunCybercue("frf --pilot " + d / "bad.json" + " " + d / "run.csv");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("bad.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("parameters.T_l"), std::string::npos) << r.out;
  // A good result adds the model's columns.
  testing::WriteFile(d / "good.json", ToJson(SomeResult(ModelKind::kMultimodal)));
  const auto ok = testing::RunCybercue("frf --pilot " + d / "good.json" + " " + d / "run.csv");
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_NE(ok.out.find("model_hpv_re"), std::string::npos);
}

}  // namespace
}  // namespace cybercue::ident
