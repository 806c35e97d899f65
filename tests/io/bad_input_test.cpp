// Bad config and stick files: one clear line naming the file and the key or
// line, a non-zero exit, and no output file left behind.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "common/cli.h"

namespace cybercue {
namespace {

using testing::RunCybercue;
using testing::TempDir;

const std::string kConfig = std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml";
const std::string kRef = std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv";

std::string ReplaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture text not found: " << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

struct ConfigCase {
  const char* name;
  const char* from;
  const char* to;
  const char* expect;  // regex the one-line error must match
};

void PrintTo(const ConfigCase& c, std::ostream* os) { *os << c.name; }

class BadConfigTest : public ::testing::TestWithParam<ConfigCase> {};

TEST_P(BadConfigTest, FailsCleanly) {
  const auto& c = GetParam();
  TempDir dir;
  // Keep relative paths (criterion, pilots) valid by writing beside the original.
  std::string text = testing::ReadFile(kConfig);
  text = ReplaceOnce(text, c.from, c.to);
  const std::string cfg = dir / "bad.yaml";
  testing::WriteFile(cfg, text);
  std::filesystem::copy(std::string(CYBERCUE_CONFIG_DIR) + "/criteria", dir / "criteria",
                        std::filesystem::copy_options::recursive);
  const std::string out = dir / "run.csv";
  const auto r = RunCybercue("replay --config " + cfg + " --condition k1-w0.5 --stick " + kRef + " --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(c.expect))) << r.out;
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadConfigTest,
    ::testing::Values(
        ConfigCase{"unknown_top", "stick_gain: 1.0", "stick_gian: 1.0", "key 'stick_gian': unknown key"},
        ConfigCase{"unknown_nested", "    rtol: 1.0e-8", "    rtoll: 1.0e-8",
                   "key 'aircraft.integrator.rtoll': unknown key"},
        ConfigCase{"missing", "  num: [4.627, 9.429826]\n", "", "key 'aircraft.num': missing required key"},
        ConfigCase{"wrong_type", "stick_gain: 1.0", "stick_gain: one", "key 'stick_gain': expected a number"},
        ConfigCase{"non_finite", "stick_gain: 1.0", "stick_gain: .nan", "key 'stick_gain': value is NaN"},
        ConfigCase{"inf", "duration_s: 90 ", "duration_s: .inf ", "key 'duration_s': value must be finite"},
        ConfigCase{"improper", "den: [1, 4.646, 7.937, 0]", "den: [2]", "improper transfer function"},
        ConfigCase{"list_length", "amplitude_deg: [0.698, 0.489,", "amplitude_deg: [0.489,",
                   "expected 10 numbers, got 9"},
        ConfigCase{"integrator", "method: arkode", "method: euler", "unknown integrator 'euler'"},
        ConfigCase{"range", "sample_rate_hz: 100", "sample_rate_hz: -5", "key 'sample_rate_hz': value -5 is outside"},
        ConfigCase{"yaml_syntax", "forcing:", "forcing: [", "YAML parse error"}),
    [](const auto& info) { return std::string(info.param.name); });

struct StickCase {
  const char* name;
  int bad_row;          // 0-based data row to damage, -1 for none
  const char* content;  // replacement for that row ("" deletes), or special
  const char* expect;
};

void PrintTo(const StickCase& c, std::ostream* os) { *os << c.name; }

class BadStickTest : public ::testing::TestWithParam<StickCase> {};

std::string MakeStick(int rows) {
  std::string s = "t,u\n";
  for (int k = 0; k < rows; ++k) s += std::to_string(k / 100.0) + ",0.1\n";
  return s;
}

TEST_P(BadStickTest, FailsCleanly) {
  const auto& c = GetParam();
  TempDir dir;
  std::string stick;
  const std::string name = c.name;
  if (name == "short") {
    stick = MakeStick(8999);
  } else if (name == "no_t") {
    stick = ReplaceOnce(MakeStick(9000), "t,u", "time,u");
  } else if (name == "rate") {
    stick = "t,u\n";
    for (int k = 0; k < 9000; ++k) stick += std::to_string(k / 50.0) + ",0.1\n";
  } else if (name == "empty") {
    stick = "";
  } else {
    stick = MakeStick(9000);
    // Replace data row bad_row (line bad_row + 2).
    size_t pos = 0;
    for (int i = 0; i < c.bad_row + 1; ++i) pos = stick.find('\n', pos) + 1;
    const size_t end = stick.find('\n', pos);
    stick.replace(pos, end - pos, c.content);
  }
  testing::WriteFile(dir / "stick.csv", stick);
  const std::string out = dir / "run.csv";
  const auto r = RunCybercue("replay --condition k1-w0.5 --stick " + dir / "stick.csv" + " --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(c.expect))) << r.out;
  EXPECT_NE(r.out.find("stick.csv"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadStickTest,
    ::testing::Values(StickCase{"short", -1, "", "too short: 8999 rows, need 9000"},
                      StickCase{"no_t", -1, "", "missing column 't'"}, StickCase{"rate", -1, "", "wrong sample rate"},
                      StickCase{"empty", -1, "", "file is empty"},
                      StickCase{"nan", 4000, "40.000000,nan", "stick.csv:4002: column 'u': value is NaN"},
                      StickCase{"inf", 17, "0.170000,inf", "stick.csv:19: column 'u': value is infinite"},
                      StickCase{"non_monotonic", 300, "2.980000,0.1", "stick.csv:302: time is not increasing"},
                      StickCase{"missing_time", 10, ",0.1", "stick.csv:12: column 't': not a number"},
                      StickCase{"missing_cell", 10, "0.100000", "stick.csv:12: expected 2 values, got 1"},
                      StickCase{"text", 5, "0.050000,abc", "stick.csv:7: column 'u': not a number: 'abc'"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(BadInput, UnknownConditionListsTheConfiguredOnes) {
  TempDir dir;
  const auto r = RunCybercue("replay --condition k1-w0.55x --stick " + kRef + " --out " + dir / "o.csv");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("unknown condition"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("one-to-one"), std::string::npos) << r.out;
}

TEST(BadInput, MissingFileIsNamed) {
  TempDir dir;
  const auto r = RunCybercue("replay --condition k1-w0.5 --stick " + dir / "nope.csv" + " --out " + dir / "o.csv");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("nope.csv: cannot open file"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cybercue
