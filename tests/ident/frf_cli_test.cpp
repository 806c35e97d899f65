// `cybercue frf` and `identify --frf` put their rows at the experiment
// config's forcing table (the seed's Table 1: n omega_m, omega_m = 2 pi/81.92
// rad/s, the n lists written out here), over the window actually used, and
// refuse windows whose Fourier coefficients would leak (truncated runs, a
// start that leaves partial periods) instead of printing wrong describing
// functions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <vector>

#include "common/cli.h"
#include "cybercue/io/csv.h"

namespace cybercue {
namespace {

using testing::RunCybercue;
using testing::TempDir;

constexpr double kOmegaRel = 1e-9;  // the CSV's 10 significant digits

std::string FirstLines(const std::string& text, int n) {
  std::istringstream in(text);
  std::string line, out;
  for (int i = 0; i < n && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

std::string ShippedConfig() { return std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml"; }

// The seed's Table 1, target and disturbance n, sorted, in rad/s.
std::vector<double> Table1(double changed_target_n = 6) {
  std::vector<double> n = {
      changed_target_n, 13, 27, 41, 53, 73, 103, 139, 194, 229, 5, 11, 23, 37, 51, 71, 101, 137, 171, 226};
  std::vector<double> w;
  for (double k : n) w.push_back(k * 2.0 * std::numbers::pi / 81.92);
  std::sort(w.begin(), w.end());
  return w;
}

void ExpectRowsAt(const std::string& csv, const std::vector<double>& omega) {
  const auto t = io::ReadCsv(csv, true);
  const auto& got = t.Column("omega");
  ASSERT_EQ(got.size(), omega.size()) << csv;
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], omega[i], kOmegaRel * omega[i]) << i;
}

// A lab's record: the last 8192 samples of a 90 s run, the clock from 0.
void WriteWindowOnly(const std::string& full, const std::string& out) {
  std::istringstream in(testing::ReadFile(full));
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  std::string text = header + "\n";
  for (size_t k = rows.size() - 8192; k < rows.size(); ++k) {
    const size_t comma = rows[k].find(',');
    char t[32];
    std::snprintf(t, sizeof t, "%.2f", static_cast<double>(k - (rows.size() - 8192)) * 0.01);
    text += t + rows[k].substr(comma) + "\n";
  }
  testing::WriteFile(out, text);
}

class FrfCliRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    ASSERT_EQ(RunCybercue("simulate --condition k1-w0.5 --remnant off --out " + *dir_ / "full.csv").exit_code, 0);
    WriteWindowOnly(*dir_ / "full.csv", *dir_ / "window.csv");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string F(const std::string& name) { return *dir_ / name; }
  static TempDir* dir_;
};
TempDir* FrfCliRuns::dir_ = nullptr;

TEST_F(FrfCliRuns, TruncatedRunsAreRejected) {
  TempDir d;
  testing::WriteFile(d / "half.csv", FirstLines(testing::ReadFile(F("full.csv")), 5000));
  for (const std::string args : {"frf " + d / "half.csv" + " --config " + ShippedConfig(), "frf " + d / "half.csv"}) {
    const auto r = RunCybercue(args + " --out " + d / "out.csv");
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.out;
    EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find("half.csv"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(d / "out.csv"));
  }
  // The full run is accepted: 20 forcing frequencies, one row each.
  const auto ok = RunCybercue("frf " + F("full.csv") + " --out " + d / "out.csv");
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  ExpectRowsAt(d / "out.csv", Table1());
}

// A run that holds only the window: its rows are at the config's table,
// with --config or without (the shipped config), and an explicit start at
// its first sample is the same window.
TEST_F(FrfCliRuns, WindowOnlyRunGivesRowsAtTheForcingTable) {
  TempDir d;
  const auto a = RunCybercue("frf " + F("window.csv") + " --config " + ShippedConfig() + " --out " + d / "a.csv");
  ASSERT_EQ(a.exit_code, 0) << a.out;
  ExpectRowsAt(d / "a.csv", Table1());
  const auto b = RunCybercue("frf " + F("window.csv") + " --out " + d / "b.csv");
  ASSERT_EQ(b.exit_code, 0) << b.out;
  const auto c = RunCybercue("frf " + F("window.csv") + " --window-start 0 --out " + d / "c.csv");
  ASSERT_EQ(c.exit_code, 0) << c.out;
  EXPECT_EQ(testing::ReadFile(d / "a.csv"), testing::ReadFile(d / "b.csv"));
  EXPECT_EQ(testing::ReadFile(d / "a.csv"), testing::ReadFile(d / "c.csv"));
  // The same data as the full run's window: the same describing functions.
  const auto f = RunCybercue("frf " + F("full.csv") + " --out " + d / "f.csv");
  ASSERT_EQ(f.exit_code, 0) << f.out;
  EXPECT_EQ(testing::ReadFile(d / "a.csv"), testing::ReadFile(d / "f.csv"));
}

TEST_F(FrfCliRuns, PartialPeriodWindowIsRefusedNamingTheFlag) {
  TempDir d;
  for (const std::string args :
       {"frf " + F("full.csv") + " --window-start 3 --out " + d / "out.csv",
        "frf " + F("window.csv") + " --window-start 1 --config " + ShippedConfig() + " --out " + d / "out.csv",
        "identify " + F("full.csv") + " --window-start 3 --frf " + d / "out.csv" + " --out " + d / "r.json"}) {
    const auto r = RunCybercue(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.out;
    EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find("--window-start"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(".csv"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(d / "out.csv")) << args;
    EXPECT_FALSE(std::filesystem::exists(d / "r.json")) << args;
  }
}

// identify --frf writes its rows at the config's table too.
TEST_F(FrfCliRuns, IdentifyFrfRowsAtTheForcingTable) {
  TempDir d;
  const auto r = RunCybercue("identify " + F("full.csv") + " --frf " + d / "fit.csv");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ExpectRowsAt(d / "fit.csv", Table1());
}

// --config is honoured: runs flown with another table (target n = 7 for 6)
// get rows at that table; the shipped table refuses them, naming --config.
TEST_F(FrfCliRuns, ConfigForcingTableIsHonoured) {
  TempDir d;
  std::filesystem::copy(CYBERCUE_CONFIG_DIR, d / "config", std::filesystem::copy_options::recursive);
  std::string yaml = testing::ReadFile(d / "config/roll-tracking.yaml");
  const std::string from = "n:             [6, 13,";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "n:             [7, 13,");
  testing::WriteFile(d / "config/other.yaml", yaml);
  const std::string cfg = d / "config/other.yaml";
  ASSERT_EQ(
      RunCybercue("simulate --config " + cfg + " --condition k1-w0.5 --remnant off --out " + d / "run.csv").exit_code,
      0);
  const auto ok = RunCybercue("frf " + d / "run.csv" + " --config " + cfg + " --out " + d / "out.csv");
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  ExpectRowsAt(d / "out.csv", Table1(7));
  const auto no = RunCybercue("frf " + d / "run.csv" + " --out " + d / "no.csv");
  EXPECT_EQ(no.exit_code, 1) << no.out;
  EXPECT_EQ(testing::CountLines(no.out), 1) << no.out;
  EXPECT_NE(no.out.find("--config"), std::string::npos) << no.out;
  EXPECT_NE(no.out.find("ft"), std::string::npos) << no.out;
  EXPECT_FALSE(std::filesystem::exists(d / "no.csv"));
}

}  // namespace
}  // namespace cybercue
