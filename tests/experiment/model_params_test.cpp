// `experiment --model FILE`: the file's parameters that are not summary
// columns (the lag T_I of config/models/lead-lag.yaml) get summary.csv
// columns by the file's names, after `flagged`, equal to each unit's
// ident.json; report.md lists them; a second run reuses every unit from its
// marker (unit.json) and writes the same summary.csv; ReadSummaryCsv reads
// the column back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/experiment/report.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

constexpr double kCsvTol = 1e-9;  // relative: summary.csv writes 10 significant digits or more

TEST(ModelParams, LagOfALeadLagFileIsASummaryColumn) {
  TempDir t;
  const std::string dir = t / "runs/S1/no-motion";
  fs::create_directories(dir);
  for (int r = 1; r <= 2; ++r) {
    const auto sim = RunCybercue("simulate --condition no-motion --seed " + std::to_string(r) + " --out " + dir +
                                 "/rep" + std::to_string(r) + ".csv");
    ASSERT_EQ(sim.exit_code, 0) << sim.out;
  }
  WriteFile(t / "plan.yaml", "conditions: [no-motion]\ndata: runs\n");
  const std::string cmd = "experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") +
                          " --no-figures --progress 0 --model " + CYBERCUE_CONFIG_DIR + "/models/lead-lag.yaml";
  const auto e = RunCybercue(cmd);
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const std::string csv = ReadFile(t / "out/summary.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  ASSERT_GE(header.size(), 12u);
  EXPECT_EQ(header.substr(header.size() - 12), ",flagged,T_I") << header;
  // The value is the unit's ident.json's T_I.
  const YAML::Node j = YAML::LoadFile(t / "out/units/S1/no-motion/ident.json");
  const double ti = j["parameters"]["T_I"].as<double>();
  const std::string row = csv.substr(csv.find('\n') + 1);
  const double cell = std::stod(row.substr(row.rfind(',') + 1));
  EXPECT_NEAR(cell, ti, kCsvTol * std::abs(ti)) << row;
  const std::string report = ReadFile(t / "out/report.md");
  EXPECT_NE(report.find("## Model-file parameters"), std::string::npos);
  EXPECT_NE(report.find("| subject | condition | T_I |"), std::string::npos) << report;
  // Reused from unit.json: the same summary.
  const auto again = RunCybercue(cmd);
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_EQ(ReadFile(t / "out/summary.csv"), csv);
  EXPECT_NE(ReadFile(t / "out/units/S1/no-motion/unit.json").find("\"model_params\": {\"K_v\""), std::string::npos);
  const auto rows = ReadSummaryCsv(t / "out/summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].model_params.size(), 1u);
  EXPECT_EQ(rows[0].model_params[0].first, "T_I");
  EXPECT_NEAR(rows[0].model_params[0].second, ti, kCsvTol * std::abs(ti));
}

// A plan's simulated subject of a pilot-model file: a lag-lead pilot (the
// course's gain-element finding, T_I 2.5 s) flown by its structure, whose
// lag the identifier with the same file gives back within 3 standard
// errors (the identifier does not know the plan's values); pilot.yaml has
// the truth by the file's names.
constexpr double kWithinSe = 3.0;
const char* kLagLeadSubject =
    "{model: %s, K_v: 4, T_L: 0.3, T_I: 2.5, tau_v: 0.25, K_m: 0, tau_m: 0.18, omega_nm: 10, zeta_nm: 0.3, "
    "remnant: {K_n: 0.006, T_n: 0.2}}";

std::string LagLeadPlan(const std::string& subject_format, const std::string& model) {
  char subject[512];
  std::snprintf(subject, sizeof subject, subject_format.c_str(), model.c_str());
  return "repetitions: 2\nseed: 3\nconditions:\n"
         "  - {name: gain, washout: no-motion, controlled_element: {num: [1], den: [0.01, 1]}}\n"
         "subjects:\n  S1:\n    gain: " +
         std::string(subject) + "\n";
}

TEST(ModelParams, PlanSubjectOfAModelFileIsFlownByItsStructure) {
  TempDir t;
  const std::string model = std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml";
  WriteFile(t / "plan.yaml", LagLeadPlan(kLagLeadSubject, model));
  const auto e = RunCybercue("experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") +
                             " --no-figures --progress 0 --model " + model);
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const YAML::Node truth = YAML::LoadFile(t / "out/units/S1/gain/pilot.yaml");
  EXPECT_EQ(truth["model"].as<std::string>(), model);
  EXPECT_EQ(truth["T_I"].as<double>(), 2.5);
  EXPECT_EQ(truth["remnant"]["K_n"].as<double>(), 0.006);
  const YAML::Node j = YAML::LoadFile(t / "out/units/S1/gain/ident.json");
  for (const char* k : {"K_v", "T_L", "T_I", "tau_v"}) {
    const double est = j["parameters"][k].as<double>(), se = j["std_errors"][k].as<double>();
    EXPECT_NEAR(est, truth[k].as<double>(), kWithinSe * se) << k << " " << est << " +- " << se;
  }
  EXPECT_FALSE(j["quality"]["flagged"].as<bool>());
}

// Bad subjects fail before any work, one line naming the key.
TEST(ModelParams, PlanSubjectOfAModelFileRefusesBadInput) {
  TempDir t;
  const std::string model = std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml";
  auto expect = [&](const std::string& subject, const std::string& path, const std::string& needle) {
    WriteFile(t / "plan.yaml", LagLeadPlan(subject, path));
    const auto e =
        RunCybercue("experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") + " --no-figures --progress 0");
    EXPECT_EQ(e.exit_code, 1) << e.out;
    EXPECT_NE(e.out.find(needle), std::string::npos) << e.out;
    EXPECT_EQ(std::count(e.out.begin(), e.out.end(), '\n'), 1) << e.out;
    EXPECT_FALSE(fs::exists(t / "out/summary.csv"));
  };
  const std::string s = kLagLeadSubject;
  expect(s, model + ".missing", "key 'subjects.S1.gain.model': no such pilot-model file");
  expect(std::string(s).replace(s.find("T_I: 2.5, "), 10, ""), model, "subjects.S1.gain.T_I");
  expect(std::string(s).replace(s.find("T_I: 2.5"), 8, "T_I: 2.5, T_X: 1"), model, "subjects.S1.gain.T_X");
  expect(std::string(s).replace(s.find("T_I: 2.5"), 8, "T_I: -1"), model,
         "key 'subjects.S1.gain.T_I': value -1 is outside");
}

TEST(ModelParams, BuiltInModelsAddNoColumn) {
  UnitSummary u;
  u.model_params = {{"K_v", 1.0}, {"T_L", 0.3}};  // only summary columns
  EXPECT_TRUE(ModelParamColumns({u}).empty());
  u.model_params.push_back({"T_I", 2.0});
  UnitSummary w;
  w.model_params = {{"T_L2", 0.1}, {"T_I", 1.0}};
  EXPECT_EQ(ModelParamColumns({u, w}), (std::vector<std::string>{"T_I", "T_L2"}));
}

}  // namespace
}  // namespace cybercue::experiment
