// Quality in the experiment's outputs (docs/experiment.md "Quality"): a unit
// fitted to a sine "pilot" (u a sine that does not follow e) is flagged in
// summary.csv, stats.json and report.md, and the statistics are given with
// and without it; a unit that fails is a row with its error while the other
// units are still identified and written, and the exit is non-zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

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

constexpr double kSineAmpDeg = 1.0;  // the sine "pilot": u = 1 deg sin(0.5 t)
constexpr double kSineRadPerS = 0.5;

class Quality : public ::testing::Test {
 protected:
  void Simulate(const std::string& file, int seed) {
    fs::create_directories(fs::path(file).parent_path());
    const auto r = RunCybercue("simulate --condition k1-w0.5 --seed " + std::to_string(seed) + " --out " + file);
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  // A run whose u column is replaced by the sine (the rest as flown).
  void SinePilot(const std::string& from, const std::string& to) {
    std::istringstream in(ReadFile(from));
    std::string line, out;
    std::getline(in, line);
    out += line + "\n";
    ASSERT_EQ(line.rfind("t,ft,fd,phi,e,phi_w,u", 0), 0u) << line;
    while (std::getline(in, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
      const double t = std::stod(c[0]);
      char u[40];
      std::snprintf(u, sizeof u, "%.17g", kSineAmpDeg * std::sin(kSineRadPerS * t));
      c[6] = u;
      std::string l;
      for (size_t i = 0; i < c.size(); ++i) l += (i ? "," : "") + c[i];
      out += l + "\n";
    }
    fs::create_directories(fs::path(to).parent_path());
    WriteFile(to, out);
  }
  testing::CommandResult Experiment() {
    WriteFile(t_ / "plan.yaml", "conditions: [k1-w0.5]\ndata: runs\n");
    return RunCybercue("experiment --plan " + (t_ / "plan.yaml") + " --out " + (t_ / "out") +
                       " --no-figures --progress 0 --jobs 2");
  }
  TempDir t_;
};

TEST_F(Quality, SinePilotIsFlaggedAndStatisticsComeWithAndWithoutIt) {
  for (const char* s : {"S1", "S2"})
    for (int r = 1; r <= 2; ++r)
      Simulate(t_ / ("runs/" + std::string(s) + "/k1-w0.5/rep" + std::to_string(r) + ".csv"), 10 * (s[1] - '0') + r);
  for (int r = 1; r <= 2; ++r)
    SinePilot(t_ / ("runs/S1/k1-w0.5/rep" + std::to_string(r) + ".csv"),
              t_ / ("runs/S3/k1-w0.5/rep" + std::to_string(r) + ".csv"));
  const auto r = Experiment();
  ASSERT_EQ(r.exit_code, 0) << r.out;

  const auto rows = ReadSummaryCsv(t_ / "out/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_FALSE(rows[0].flagged()) << rows[0].subject;
  EXPECT_FALSE(rows[1].flagged()) << rows[1].subject;
  ASSERT_EQ(rows[2].subject, "S3");
  ASSERT_TRUE(rows[2].flagged());
  EXPECT_NE(std::find(rows[2].flags.begin(), rows[2].flags.end(), "low_vaf"), rows[2].flags.end());
  EXPECT_NE(ReadFile(t_ / "out/summary.csv").find("\nS3,k1-w0.5,"), std::string::npos);

  const YAML::Node stats = YAML::LoadFile(t_ / "out/stats.json");
  EXPECT_EQ(stats["statistics"].as<std::string>(), "all units");
  ASSERT_EQ(stats["flagged_units"].size(), 1u);
  EXPECT_EQ(stats["flagged_units"][0]["subject"].as<std::string>(), "S3");
  // All units: 3 values; without the flagged one: S1 and S2, whose mean is
  // the mean of their summary rows.
  const auto all = stats["parameters"]["K_v"]["by_condition"]["k1-w0.5"];
  const auto clean = stats["parameters_unflagged"]["K_v"]["by_condition"]["k1-w0.5"];
  EXPECT_EQ(all["n"].as<int>(), 3);
  EXPECT_EQ(clean["n"].as<int>(), 2);
  constexpr double kTolRel = 1e-12;
  const double mean12 = 0.5 * (rows[0].values[0] + rows[1].values[0]);
  EXPECT_NEAR(clean["mean"].as<double>(), mean12, kTolRel * mean12);

  const std::string report = ReadFile(t_ / "out/report.md");
  EXPECT_NE(report.find("| S3 | k1-w0.5 † |"), std::string::npos) << report;
  EXPECT_NE(report.find("VAF below 50 %"), std::string::npos) << report;
  EXPECT_NE(report.find("1 of 3 units flagged"), std::string::npos) << report;
  EXPECT_NE(report.find("### The same without the flagged units"), std::string::npos) << report;

  // --exclude-flagged makes the other set the default.
  const auto x = RunCybercue("experiment --plan " + (t_ / "plan.yaml") + " --out " + (t_ / "out") +
                             " --no-figures --progress 0 --exclude-flagged");
  ASSERT_EQ(x.exit_code, 0) << x.out;
  const YAML::Node stats2 = YAML::LoadFile(t_ / "out/stats.json");
  EXPECT_EQ(stats2["statistics"].as<std::string>(), "unflagged units");
  EXPECT_EQ(stats2["parameters"]["K_v"]["by_condition"]["k1-w0.5"]["n"].as<int>(), 2);
  EXPECT_EQ(stats2["parameters_all"]["K_v"]["by_condition"]["k1-w0.5"]["n"].as<int>(), 3);
}

TEST_F(Quality, FailingUnitIsNamedAndTheOthersAreWritten) {
  Simulate(t_ / "runs/S1/k1-w0.5/rep1.csv", 1);
  Simulate(t_ / "runs/S2/k1-w0.5/rep1.csv", 2);
  // S2's second run: the first 20 s only (header + 2000 rows).
  const std::string full = ReadFile(t_ / "runs/S2/k1-w0.5/rep1.csv");
  size_t pos = 0;
  for (int i = 0; i < 2001; ++i) pos = full.find('\n', pos) + 1;
  WriteFile(t_ / "runs/S2/k1-w0.5/rep2.csv", full.substr(0, pos));
  Simulate(t_ / "runs/S3/k1-w0.5/rep1.csv", 3);
  const auto r = Experiment();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("S2/k1-w0.5: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rep2.csv: 2000 samples, fewer than the 9000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 of 3 units failed"), std::string::npos) << r.out;

  const auto rows = ReadSummaryCsv(t_ / "out/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].error.empty());
  EXPECT_TRUE(std::isfinite(rows[0].values[0]));
  EXPECT_TRUE(std::isfinite(rows[2].values[0]));
  EXPECT_EQ(rows[1].flags, std::vector<std::string>{"failed"});
  EXPECT_NE(rows[1].error.find("2000 samples"), std::string::npos) << rows[1].error;
  EXPECT_TRUE(std::isnan(rows[1].values[0]));
  const std::string report = ReadFile(t_ / "out/report.md");
  EXPECT_NE(report.find("1 unit(s) failed"), std::string::npos) << report;
  EXPECT_NE(report.find("| S2 | k1-w0.5 | failed: "), std::string::npos) << report;
  EXPECT_TRUE(fs::exists(t_ / "out/units/S1/k1-w0.5/ident.json"));
  EXPECT_TRUE(fs::exists(t_ / "out/units/S3/k1-w0.5/ident.json"));
  EXPECT_FALSE(fs::exists(t_ / "out/units/S2/k1-w0.5/unit.json"));  // redone next time
}

}  // namespace
}  // namespace cybercue::experiment
