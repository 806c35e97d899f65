// Every input the fuzzers found a defect with (fuzz/regressions/<loader>/,
// docs/hardening.md), loaded the way its fuzz target loads it: written as
// config/<subdir>/fuzz-input<ext> inside a scratch copy of config/, so relative
// references resolve as in the fuzz run. Each must either load or throw
// cybercue::InputError with a one-line message naming the file; any other
// exception fails the test. Inputs listed in kExpected must fail with that
// fragment in the message (what the fix makes of them).
// One executable for all loaders: each test executable links every library.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/cueing/tune.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/session/manifest.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/error.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/session/protocol.h"
#include "cybercue/stick/stick_profile.h"
#include "cybercue/transport/host_log.h"
#include "cybercue/washout/chain.h"

namespace cybercue {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(CYBERCUE_CONFIG_DIR) / ".." / "fuzz" / "regressions";

// As fuzz/<loader>_fuzz.cpp: where the input goes and which loader reads it.
struct Loader {
  std::string subdir;
  std::string ext;
  std::function<void(const std::string& file, const std::string& config_dir)> load;
};

const std::map<std::string, Loader>& Loaders() {
  static const std::map<std::string, Loader> m = {
      {"experiment_config", {"", ".yaml", [](auto& f, auto&) { config::LoadTaskConfig(f); }}},
      {"pilot", {"pilots", ".yaml", [](auto& f, auto&) { config::LoadPilotFile(f); }}},
      {"identifier_json", {"pilots", ".json", [](auto& f, auto&) { config::LoadPilotFile(f); }}},
      {"platform", {"platform", ".yaml", [](auto& f, auto&) { config::LoadPlatformConfig(f); }}},
      {"washout_chain", {"washout", ".yaml", [](auto& f, auto&) { config::LoadChainSpec(f); }}},
      {"criterion", {"criteria", ".yaml", [](auto& f, auto&) { config::LoadSchroederCriterion(f); }}},
      {"plan",
       {"experiments", ".yaml",
        [](auto& f, auto& c) { experiment::LoadPlan(f, config::LoadTaskConfig(c + "/roll-tracking.yaml")); }}},
      {"protocol", {"protocols", ".yaml", [](auto& f, auto&) { session::LoadProtocol(f, {}); }}},
      {"stick_profile", {"sticks", ".yaml", [](auto& f, auto&) { stick::LoadStickProfile(f); }}},
      {"omct", {"omct", ".yaml", [](auto& f, auto&) { cueing::LoadOmctDefinition(f); }}},
      {"stick_csv", {"", ".csv", [](auto& f, auto&) { io::LoadStickCsv(f, 0.01, 50); }}},
      {"run_csv", {"", ".csv", [](auto& f, auto&) { io::ReadRunCsv(f); }}},
      {"host_log", {"", ".lcm", [](auto& f, auto&) { transport::ReadHostLog(f); }}},
      {"tune_spec", {"tune", ".yaml", [](auto& f, auto&) { cueing::LoadTuneSpec(f); }}},
      {"omct_target",
       {"tune", ".yaml",
        [](auto& f, auto&) {
          cueing::TuneObjective o;
          cueing::LoadOmctTarget(f, &o);
        }}},
      {"aircraft_motion", {"tune", ".csv", [](auto& f, auto&) { cueing::ReadAircraftMotionCsv(f, 0.01); }}},
      {"result_file", {"pilots", ".json", [](auto& f, auto&) { ident::LoadResultFile(f); }}},
      {"session_manifest", {"sessions", ".json", [](auto& f, auto&) { session::ReadManifest(f); }}},
  };
  return m;
}

// "<loader>/<file>" -> a fragment the fixed loader's message contains.
const std::map<std::string, std::string> kExpected = {
    // yaml-cpp quotes the offending byte of a bad escape ("\<newline>"): it
    // used to reach the message raw and split it over two lines.
    {"experiment_config/parse-error-control-char.yaml", "YAML parse error: unknown escape character: \\x0a"},
    {"identifier_json/parse-error-control-char.json", "YAML parse error: unknown escape character: \\x0a"},
    {"platform/parse-error-control-char.yaml", "YAML parse error: unknown escape character: \\x0a"},
    {"protocol/parse-error-control-char.yaml", "YAML parse error: unknown escape character: \\x0a"},
    {"washout_chain/parse-error-control-char.yaml", "YAML parse error: unknown escape character: \\x0a"},
    // The session manifest quoted yaml-cpp's message itself (not through
    // YamlMap): InputError now escapes control characters for every thrower.
    {"session_manifest/yaml-escape-control-char.json", "unknown escape character: \\x0a"},
    // An element of "inputs" that is a scalar used to escape as YAML::BadSubscript.
    {"session_manifest/input-not-an-object.json", "inputs[2]: expected an object"},
    // A quoted key "a\nb" is echoed escaped.
    {"pilot/newline-in-key.yaml", "key 'a\\x0ab': unknown key"},
    // Keys that are lists or maps used to escape as YAML::TypedBadConversion.
    {"pilot/list-as-key.yaml", "top level: keys must be plain strings, not lists or maps"},
    {"pilot/map-as-key-nested.yaml", "'remnant': keys must be plain strings, not lists or maps"},
    // A region without `polygon` used to escape as YAML::InvalidNode.
    {"criterion/region-without-polygon.yaml", "key 'regions[1].polygon': needs at least 3 [gain, phase_deg] vertices"},
};

std::vector<std::string> RegressionFiles() {
  std::vector<std::string> out;
  if (!fs::is_directory(kRegressions)) return out;
  for (const auto& d : fs::directory_iterator(kRegressions))
    if (d.is_directory())
      for (const auto& f : fs::directory_iterator(d.path()))
        if (f.is_regular_file()) out.push_back(d.path().filename().string() + "/" + f.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class LoaderFuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(LoaderFuzzRegression, LoadsOrThrowsOneLineInputError) {
  const std::string rel = GetParam();
  const std::string loader_name = rel.substr(0, rel.find('/'));
  const auto it = Loaders().find(loader_name);
  ASSERT_NE(it, Loaders().end()) << "fuzz/regressions/" << loader_name
                                 << " has no loader in this test (add it as in fuzz/)";
  const Loader& loader = it->second;

  testing::TempDir scratch;
  const fs::path config = scratch.path() / "config";
  fs::copy(CYBERCUE_CONFIG_DIR, config, fs::copy_options::recursive);
  fs::create_directories(config / loader.subdir);  // sessions/ is not in config/
  const std::string input = (config / loader.subdir / ("fuzz-input" + loader.ext)).lexically_normal().string();
  fs::copy_file(kRegressions / rel, input);

  const auto expected = kExpected.find(rel);
  try {
    loader.load(input, config.string());
    EXPECT_EQ(expected, kExpected.end()) << rel << " loaded; expected an InputError with '" << expected->second << "'";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "not one line: " << m;
    EXPECT_EQ(m.find('\r'), std::string::npos) << "not one line: " << m;
    EXPECT_NE(m.find("fuzz-input"), std::string::npos) << "does not name the file: " << m;
    if (expected != kExpected.end())
      EXPECT_NE(m.find(expected->second), std::string::npos) << "message: " << m << "\nexpected: " << expected->second;
  } catch (const std::exception& e) {
    ADD_FAILURE() << rel << ": escaped as a non-InputError exception: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, LoaderFuzzRegression, ::testing::ValuesIn(RegressionFiles()), [](const auto& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

TEST(LoaderFuzzRegression, EveryExpectedInputIsCommitted) {
  const auto files = RegressionFiles();
  for (const auto& [rel, fragment] : kExpected)
    EXPECT_NE(std::find(files.begin(), files.end(), rel), files.end()) << "fuzz/regressions/" << rel << " is missing";
}

}  // namespace
}  // namespace cybercue
