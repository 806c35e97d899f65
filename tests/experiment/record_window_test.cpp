// Recorded runs as labs deliver them: `cybercue experiment` on runs that
// hold only the measurement window, cut from a longer run (so they start
// mid-flight, not at rest), without --window-start. The unit is identified
// over the record's last measurement_window_s with the initial state
// estimated, and its estimates agree with those of the full runs within
// their standard errors (the same pilot, the same samples but for the
// run-in and the transient the identifier discards).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/task/run_record.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

// Agreement of the window-only estimate with the full run's, in standard
// errors of the window-only estimate.
constexpr double kTolSe = 1.0;
constexpr int kWindowSamples = 8192;  // the shipped config's 81.92 s at 100 Hz

// The last `n` samples of a run file, restarted at k = 0, t = 0: a record of
// the window alone, starting mid-flight.
void CutToWindow(const std::string& in, const std::string& out, size_t n) {
  const io::RunData r = io::ReadRunCsv(in);
  const size_t b = r.size() - n;
  task::RunRecord w;
  auto tail = [&](const std::vector<double>& x) {
    return x.empty() ? x : std::vector<double>(x.begin() + static_cast<long>(b), x.end());
  };
  for (size_t k = 0; k < n; ++k) w.t.push_back(static_cast<double>(k) / 100.0);
  w.ft = tail(r.ft);
  w.fd = tail(r.fd);
  w.phi = tail(r.phi);
  w.e = tail(r.e);
  w.phi_w = tail(r.phi_w);
  w.u = tail(r.u);
  io::WriteRunCsv(out, task::ToRunRows(w));
}

TEST(RecordWindow, WindowOnlyRunsGiveTheFullRunsEstimates) {
  TempDir t;
  const std::string cond = "k1-w0.5";
  for (const char* set : {"full", "window"}) fs::create_directories(t / (std::string(set) + "/S1/" + cond));
  for (int r = 1; r <= 2; ++r) {
    const std::string full = t / ("full/S1/" + cond + "/rep" + std::to_string(r) + ".csv");
    const auto sim = RunCybercue("simulate --condition " + cond + " --seed " + std::to_string(r) + " --out " + full);
    ASSERT_EQ(sim.exit_code, 0) << sim.out;
    CutToWindow(full, t / ("window/S1/" + cond + "/rep" + std::to_string(r) + ".csv"), kWindowSamples);
  }
  YAML::Node j[2];
  int i = 0;
  for (const char* set : {"full", "window"}) {
    const std::string plan = t / (std::string(set) + ".yaml");
    WriteFile(plan, "conditions: [" + cond + "]\ndata: " + set + "\n");
    const auto e = RunCybercue("experiment --plan " + plan + " --out " + (t / (std::string("out-") + set)) +
                               " --no-figures --progress 0");
    ASSERT_EQ(e.exit_code, 0) << set << ": " << e.out;
    j[i++] = YAML::Load(ReadFile(t / (std::string("out-") + set + "/units/S1/" + cond + "/ident.json")));
  }
  const YAML::Node &full = j[0], &win = j[1];
  // The full runs start at rest; the cut ones are detected as not at rest,
  // their canal state estimated and the fast modes' 3 s discarded.
  EXPECT_TRUE(full["record_start"]["at_rest"].as<bool>());
  EXPECT_FALSE(win["record_start"]["at_rest"].as<bool>());
  EXPECT_EQ(win["record_start"]["handling"].as<std::string>(), "transient_discarded");
  EXPECT_NEAR(win["window"]["start"].as<double>(), 3.0, 1e-9);
  EXPECT_EQ(full["window"]["samples"].as<int>(), kWindowSamples);
  EXPECT_FALSE(win["quality"]["flagged"].as<bool>());
  // `identify` takes the same runs the same way (no --window-start either):
  // the unit's ident.json, wall time aside.
  {
    const YAML::Node marker = YAML::LoadFile(t / ("out-window/units/S1/" + cond + "/unit.json"));
    const std::string dir = t / ("window/S1/" + cond);
    const auto id = RunCybercue("identify --seed " + marker["identify_seed"].as<std::string>() + " --out " +
                                (t / "identify.json") + " " + dir + "/rep1.csv " + dir + "/rep2.csv");
    ASSERT_EQ(id.exit_code, 0) << id.out;
    const std::regex secs("\"seconds\": [0-9.e+-]+");
    EXPECT_EQ(std::regex_replace(ReadFile(t / "identify.json"), secs, ""),
              std::regex_replace(ReadFile(t / ("out-window/units/S1/" + cond + "/ident.json")), secs, ""));
  }
  for (const char* p : {"K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"}) {
    const double a = full["parameters"][p].as<double>(), b = win["parameters"][p].as<double>();
    const double se = win["std_errors"][p].as<double>();
    EXPECT_LE(std::abs(b - a), kTolSe * se)
        << p << ": full runs " << a << ", window only " << b << " (SE " << se << ")";
  }
}

// A run shorter than the window is still refused, naming both counts (the
// unit fails; its error is in summary.csv and on stderr).
TEST(RecordWindow, RunShorterThanTheWindowIsRefused) {
  TempDir t;
  fs::create_directories(t / "data/S1/no-motion");
  const std::string full = t / "full.csv";
  ASSERT_EQ(RunCybercue("simulate --condition no-motion --out " + full).exit_code, 0);
  CutToWindow(full, t / "data/S1/no-motion/rep1.csv", 5000);
  WriteFile(t / "plan.yaml", "conditions: [no-motion]\ndata: data\n");
  const auto e =
      RunCybercue("experiment --plan " + (t / "plan.yaml") + " --out " + (t / "out") + " --no-figures --progress 0");
  EXPECT_EQ(e.exit_code, 1) << e.out;
  EXPECT_NE(e.out.find("5000 samples, fewer than the 9000"), std::string::npos) << e.out;
}

}  // namespace
}  // namespace cybercue::experiment
