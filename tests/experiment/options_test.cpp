// `cybercue experiment` takes the identifier's options as `cybercue identify`
// does (apps/cybercue/ident_inputs.h): a unit identified with --window-start,
// --initial-state, --noise-ar and --min-vaf gives the ident.json that
// `identify` writes for the same runs with the same options and the unit's
// identifier seed (compared without the wall time).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

std::string WithoutSeconds(const std::string& json) {
  return std::regex_replace(json, std::regex("\"seconds\": [0-9.e+-]+"), "\"seconds\": -");
}

TEST(IdentifierOptions, ExperimentUnitEqualsIdentify) {
  TempDir t;
  const std::string dir = t / "runs/S1/k1-w0.5";
  fs::create_directories(dir);
  for (int r = 1; r <= 2; ++r) {
    const auto sim = RunCybercue("simulate --condition k1-w0.5 --seed " + std::to_string(r) + " --out " + dir + "/rep" +
                                 std::to_string(r) + ".csv");
    ASSERT_EQ(sim.exit_code, 0) << sim.out;
  }
  WriteFile(t / "plan.yaml", "conditions: [k1-w0.5]\ndata: runs\n");
  const std::string opts = "--window-start 8.08 --initial-state rest --noise-ar 0 --min-vaf 95";
  const auto e = RunCybercue("experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") +
                             " --no-figures --progress 0 " + opts);
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const std::string unit = t / "out/units/S1/k1-w0.5";
  const YAML::Node marker = YAML::LoadFile(unit + "/unit.json");
  const std::string seed = marker["identify_seed"].as<std::string>();
  const auto id = RunCybercue("identify " + opts + " --seed " + seed + " --out " + (t / "identify.json") + " " + dir +
                              "/rep1.csv " + dir + "/rep2.csv");
  ASSERT_EQ(id.exit_code, 0) << id.out;
  const std::string a = ReadFile(unit + "/ident.json"), b = ReadFile(t / "identify.json");
  EXPECT_EQ(WithoutSeconds(a), WithoutSeconds(b));
  // (An explicit window must still hold whole forcing periods for the
  // describing functions: 8.08 s, the default start, given explicitly.)
  // The options did reach the identifier: the window, the white noise model,
  // and the threshold (a 95 % VAF is not reached: low_vaf).
  const YAML::Node j = YAML::Load(a);
  EXPECT_EQ(j["window"]["start"].as<double>(), 8.08);
  EXPECT_EQ(j["quality"]["min_vaf"].as<double>(), 95.0);
  EXPECT_TRUE(j["quality"]["low_vaf"].as<bool>());
  EXPECT_NE(ReadFile(t / "out/summary.csv").find("low_vaf"), std::string::npos);
  // rms_e covers the same window: the report says where it starts.
  EXPECT_NE(ReadFile(t / "out/report.md").find("(t = 8.08 s to the run's end)"), std::string::npos);
}

TEST(IdentifierOptions, BadValueIsOneLine) {
  TempDir t;
  WriteFile(t / "plan.yaml", "conditions: [k1-w0.5]\ndata: runs\n");
  const auto r =
      RunCybercue("experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") + " --initial-state sometimes");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("--initial-state: expected auto, rest or estimate"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(t / "out"));
}

}  // namespace
}  // namespace cybercue::experiment
