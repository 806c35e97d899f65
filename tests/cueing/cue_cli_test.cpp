// `cybercue cue`: the command writes what cueing::Cue computes (bit for bit),
// in the documented column order (docs/cueing.md), and every bad input is one line naming the
// file, line or column, exit 1, with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/units.h"

namespace cybercue {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

std::string Config(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

// A 20 s flight-like motion at `rate`, fz total (accelerometer).
std::string MotionText(double rate, const std::string& header_comment = "# specific_force: total\n") {
  std::ostringstream s;
  s << "# a test motion\n" << header_comment << "t,fx,fy,fz,p,q,r\n";
  const int n = static_cast<int>(20 * rate) + 1;
  char buf[256];
  for (int k = 0; k < n; ++k) {
    const double t = k / rate;
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, 0.5 * std::sin(0.8 * t),
                  0.3 * std::sin(1.3 * t), -kGravity + 0.4 * std::sin(t), 0.05 * std::sin(0.6 * t),
                  0.04 * std::sin(1.1 * t), 0.02 * std::sin(0.4 * t));
    s << buf;
  }
  return s.str();
}

std::string Args(const std::string& motion, const std::string& out, const std::string& extra = "") {
  return "cue --motion " + motion + " --washout classical --no-figures --out " + out + " " + extra;
}

TEST(CueCliTest, WritesTheApiResultInTheDocumentedColumnOrder) {
  TempDir d;
  WriteFile(d / "m.csv", MotionText(100));
  const auto r = RunCybercue(Args(d / "m.csv", d / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string csv = ReadFile(d / "out/cue.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,fx,fy,fz,p,q,r,x,y,z,roll,pitch,yaw,l1,l2,l3,l4,l5,l6,limited,f_x_sim,f_y_sim,f_z_sim,p_sim,q_sim,"
            "r_sim,fx_perc,fy_perc,fz_perc,p_perc,q_perc,r_perc,f_x_sim_perc,f_y_sim_perc,f_z_sim_perc,p_sim_perc,"
            "q_sim_perc,r_sim_perc");
  // The same numbers as the C++ API, byte for byte.
  cueing::CueOptions opt;
  opt.washout_label = Config("washout/classical.yaml");
  opt.platform_label = config::DefaultPlatformFile();
  const auto res =
      cueing::Cue(cueing::ReadMotionCsv(d / "m.csv"), config::LoadChainSpec(Config("washout/classical.yaml")),
                  config::LoadPlatformConfig(config::DefaultPlatformFile()), opt);
  EXPECT_TRUE(csv == cueing::CueCsvText(res));
  const std::string js = ReadFile(d / "out/cue.json");
  for (const char* key : {"\"rms_difference\"", "\"correlation\"", "\"perceived_rms_difference\"",
                          "\"perceived_correlation\"", "\"stroke_used\"", "\"peak_leg_speed\"", "\"limited_ticks\"",
                          "\"specific_force\": \"total\"", "\"hold\": \"linear\"", "\"rate_hz\": 100"})
    EXPECT_NE(js.find(key), std::string::npos) << key;
  EXPECT_FALSE(fs::exists(d / "out/figures"));  // --no-figures
}

TEST(CueCliTest, HoldRateAndConventionFlagsAreUsed) {
  TempDir d;
  WriteFile(d / "m.csv", MotionText(120, ""));
  const auto r =
      RunCybercue(Args(d / "m.csv", d / "out", "--specific-force total --hold zoh --rate 100 --no-actuator"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string js = ReadFile(d / "out/cue.json");
  for (const char* key : {"\"hold\": \"zoh\"", "\"rate_hz\": 100", "\"file_rate_hz\": 120", "\"actuator\": false"})
    EXPECT_NE(js.find(key), std::string::npos) << key << "\n" << js;
  const auto tab = ReadFile(d / "out/cue.csv");
  EXPECT_EQ(std::count(tab.begin(), tab.end(), '\n'), 1 + 2001);  // 20 s at 100 Hz
}

struct BadCase {
  const char* name;
  std::string motion;  // file text
  std::string extra;   // more arguments
  std::string expect;  // a piece of the one-line message
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  if (i != std::string::npos) s.replace(i, from.size(), to);
  return s;
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }
class CueBadInputTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(CueBadInputTest, OneLineExitOneNothingWritten) {
  const auto& c = GetParam();
  TempDir d;
  WriteFile(d / "m.csv", c.motion);
  const auto r = RunCybercue(Args(d / "m.csv", d / "out", c.extra));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find(c.expect), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out")) << "partial output";
}

const std::string kGood = MotionText(100);

// kGood with cell `col` of file line `line` (1-based) set to `v`.
std::string SetCell(const std::string& text, int line, int col, const std::string& v) {
  std::istringstream in(text);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) {
    if (i == line) {
      std::vector<std::string> cells;
      std::stringstream ls(l);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      cells[static_cast<size_t>(col)] = v;
      l.clear();
      for (size_t c = 0; c < cells.size(); ++c) l += (c ? "," : "") + cells[c];
    }
    out += l + "\n";
  }
  return out;
}
// Appends ",<v>" to every line from `from` on.
std::string AppendCell(const std::string& text, int from, const std::string& header, const std::string& v) {
  std::istringstream in(text);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) {
    if (i == from)
      l += "," + header;
    else if (i > from)
      l += "," + v;
    out += l + "\n";
  }
  return out;
}

std::string GravityMessage() {
  double mean = 0.0;
  for (int k = 0; k < 100; ++k) mean += -kGravity + 0.4 * std::sin(k / 100.0);
  char buf[200];
  std::snprintf(
      buf, sizeof buf,
      "m.csv: fz looks like it includes gravity (mean %.2f m/s^2 over the first 1 s): pass --specific-force total",
      mean / 100.0);
  return buf;
}

// Line numbers: 1 and 2 are comments, 3 the header, row k is line 4 + k.
INSTANTIATE_TEST_SUITE_P(
    Cases, CueBadInputTest,
    ::testing::Values(
        BadCase{"NotIncreasing", SetCell(kGood, 9, 0, "0.01"), "", "m.csv:9: t is not increasing"},
        BadCase{"NotUniform", SetCell(kGood, 9, 0, "0.052"), "", "m.csv:9: t is not uniform"},
        BadCase{"MissingColumn", SetCell(kGood, 3, 6, "rr"), "", "m.csv:3: missing column 'r'"},
        BadCase{"MissingAttitudeColumn", AppendCell(kGood, 3, "phi", "0"), "", "m.csv:3: missing column 'theta'"},
        BadCase{"NaN", SetCell(kGood, 10, 3, "nan"), "", "m.csv:10: column 'fz': value is NaN"},
        BadCase{"Inf", SetCell(kGood, 4, 1, "inf"), "", "m.csv:4: column 'fx': value is infinite"},
        BadCase{"NotANumber", SetCell(kGood, 4, 1, "abc"), "", "m.csv:4: column 'fx': not a number: 'abc'"},
        BadCase{"Ragged", AppendCell(kGood, 30, "x", "1"), "", "m.csv:30: expected 7 values, got 8"},
        BadCase{"UnknownConvention", MotionText(100, "# specific_force: gravity\n"), "",
                "m.csv:2: specific_force: 'gravity' is not a convention (total, incremental)"},
        BadCase{"UndeclaredConvention", MotionText(100, ""), "", "m.csv: the specific-force convention is undeclared"},
        BadCase{"ConflictingConvention", kGood, "--specific-force incremental",
                "m.csv:2: the file declares specific_force: total, the option says incremental"},
        BadCase{"GravityUnderIncremental", MotionText(100, "# specific_force: incremental\n"), "", GravityMessage()},
        BadCase{"UnknownFlagValue", kGood, "--specific-force both",
                "--specific-force: 'both' is not total or incremental"},
        BadCase{"UnknownHold", kGood, "--hold cubic", "--hold: 'cubic' is not linear or zoh"},
        BadCase{"ZeroRate", kGood, "--rate 0", "--rate: must be a finite rate > 0 (Hz)"},
        BadCase{"TooShort", "# specific_force: total\nt,fx,fy,fz,p,q,r\n0,0,0,-9.8,0,0,0\n", "",
                "m.csv: need at least 3 samples, got 1"},
        BadCase{"Empty", "# only a comment\n", "", "m.csv: file is empty (no header line)"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CueCliTest, MissingFileAndUnknownWashout) {
  TempDir d;
  auto r = RunCybercue(Args(d / "none.csv", d / "out"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("none.csv: cannot open file"), std::string::npos) << r.out;
  WriteFile(d / "m.csv", kGood);
  r = RunCybercue("cue --motion " + d / "m.csv" + " --washout nosuch --out " + d / "out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("--washout: 'nosuch'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
}

}  // namespace
}  // namespace cybercue
