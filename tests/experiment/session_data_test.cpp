// `cybercue experiment` on data that `cybercue session` wrote
// (experiment/session_data.h, docs/experiment.md "Session data"): the config
// comes from session.json (a protocol with its own `config:` needs no
// --config; a --config of other bytes is refused), an incomplete session is
// refused unless --allow-incomplete, and the run files are counted against
// the manifest (a missing or extra file is named). The session is flown for
// real, headless: simulated pilot, no platform, fast clock, memq://.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/cli.h"
#include "cybercue/config/task_config.h"
#include "cybercue/experiment/report.h"
#include "cybercue/experiment/runner.h"
#include "cybercue/experiment/session_data.h"
#include "cybercue/session/manifest.h"

namespace cybercue::experiment {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCybercue;
using testing::TempDir;
using testing::WriteFile;

const std::string kConfigDir = CYBERCUE_CONFIG_DIR;

// The shipped config with one condition of its own ("lab-motion", K 1,
// omega 0.5 rad/s) that the shipped config does not know, and its files as
// absolute paths.
std::string LabConfig() {
  std::string c = ReadFile(kConfigDir + "/roll-tracking.yaml");
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto p = c.find(a);
    EXPECT_NE(p, std::string::npos) << a;
    if (p != std::string::npos) c.replace(p, a.size(), b);
  };
  replace("criterion: criteria/", "criterion: " + kConfigDir + "/criteria/");
  replace("platform: platform/", "platform: " + kConfigDir + "/platform/");
  replace("no-motion: pilots/", "no-motion: " + kConfigDir + "/pilots/");
  replace("motion: pilots/", "motion: " + kConfigDir + "/pilots/");
  replace("  - {name: one-to-one, K: 1.0, omega: 0.0}\n",
          "  - {name: one-to-one, K: 1.0, omega: 0.0}\n  - {name: lab-motion, K: 1.0, omega: 0.5}\n");
  return c;
}

// One subject's session, flown once per test process: 1 training and 2
// measurement runs of lab-motion, with the protocol's own config.
class SessionData : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    src_ = new TempDir;
    WriteFile(*src_ / "lab.yaml", LabConfig());
    WriteFile(*src_ / "protocol.yaml",
              "conditions: [lab-motion]\n"
              "training: {min_runs: 1, max_runs: 1, asymptote: {last: 2, change_pct: 5}}\n"
              "measurement_runs: 2\nrun_length_s: 90\nbreak_s: 0\nconfig: lab.yaml\n");
    const auto r = RunCybercue("session --protocol " + (*src_ / "protocol.yaml") + " --subject S1 --data " +
                               (*src_ / "data") + " --pilot " + kConfigDir +
                               "/pilots/motion.yaml --no-platform --fast-clock --lcm-url memq:// "
                               "--rt-priority 0 --no-mlock </dev/null");
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  static void TearDownTestSuite() {
    delete src_;
    src_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(*src_ / "data/S1/session.json"));
    fs::copy(*src_ / "data", t_ / "data", fs::copy_options::recursive);
    fs::copy(*src_ / "lab.yaml", t_ / "lab.yaml");
    WriteFile(t_ / "plan.yaml", "conditions: [lab-motion]\ndata: data/\n");
  }
  // The command of docs/human-in-the-loop.md, section 5.
  testing::CommandResult Experiment(const std::string& extra = "") {
    return RunCybercue("experiment --plan " + (t_ / "plan.yaml") + " --out " + (t_ / "results") +
                       " --no-figures --progress 0 " + extra);
  }
  void ExpectRefused(const testing::CommandResult& r, const std::vector<std::string>& needles) {
    EXPECT_EQ(r.exit_code, 1) << r.out;
    for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << n << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    EXPECT_FALSE(fs::exists(t_ / "results")) << "nothing written";
  }
  static TempDir* src_;
  TempDir t_;
};
TempDir* SessionData::src_ = nullptr;

TEST_F(SessionData, ProtocolsConfigIsTakenFromTheManifest) {
  // "lab-motion" exists only in the session's config: the plan loads only
  // with that config, and no --config is given.
  const auto r = Experiment();
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string report = ReadFile(t_ / "results/report.md");
  EXPECT_NE(report.find("config `" + (*src_ / "lab.yaml") + "`"), std::string::npos) << report;
  const YAML::Node ident = YAML::LoadFile(t_ / "results/units/S1/lab-motion/ident.json");
  EXPECT_EQ(ident["runs"].as<int>(), 2);
  EXPECT_EQ(ident["model"].as<std::string>(), "multimodal");
  // One training run against a rule over the last 2: training ended at
  // max_runs without the asymptote (the manifest's training[]), a flag of the unit.
  const session::Manifest m = session::ReadManifest(*src_ / "data/S1/session.json");
  ASSERT_EQ(m.training.size(), 1u);
  ASSERT_TRUE(m.training[0].max_runs_without_asymptote);
  const auto rows = ReadSummaryCsv(t_ / "results/summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].flags, std::vector<std::string>{kFlagTrainingWithoutAsymptote});
  EXPECT_NE(report.find("| S1 | lab-motion | training ended at max_runs without reaching the asymptote |"),
            std::string::npos)
      << report;
  // A --config with the same bytes (another path) is the same config.
  const auto same = Experiment("--config " + (t_ / "lab.yaml"));
  EXPECT_EQ(same.exit_code, 0) << same.out;
}

TEST_F(SessionData, ConfigOfOtherBytesIsRefused) {
  WriteFile(t_ / "other.yaml", LabConfig() + "# one byte more: another file\n");
  ExpectRefused(
      Experiment("--config " + (t_ / "other.yaml")),
      {"--config " + (t_ / "other.yaml"), "differs from the config the session was flown with", "session.json"});
  // The session's own config edited since: refused as well.
  WriteFile(*src_ / "lab.yaml.bak", ReadFile(*src_ / "lab.yaml"));
  WriteFile(*src_ / "lab.yaml", ReadFile(*src_ / "lab.yaml") + "# edited\n");
  const auto r = Experiment();
  fs::rename(*src_ / "lab.yaml.bak", *src_ / "lab.yaml");
  ExpectRefused(r, {"session.json: the session's config", "changed since it was flown"});
}

TEST_F(SessionData, DeletedRepetitionIsNamed) {
  fs::remove(t_ / "data/S1/lab-motion/rep2.csv");
  fs::remove(t_ / "data/S1/lab-motion/rep2.lcm");
  ExpectRefused(Experiment(),
                {"S1/session.json: the run files do not match",
                 "missing " + (t_ / "data/S1/lab-motion/rep2.csv") + " (measurement run 2 of lab-motion)", "rep2.lcm"});
}

TEST_F(SessionData, ExtraRunFileIsNamed) {
  fs::copy(t_ / "data/S1/lab-motion/rep1.csv", t_ / "data/S1/lab-motion/rep3.csv");
  fs::copy(t_ / "data/S1/lab-motion/rep1.lcm", t_ / "data/S1/lab-motion/rep3.lcm");
  ExpectRefused(Experiment(), {"not in the manifest " + (t_ / "data/S1/lab-motion/rep3.csv")});
}

TEST_F(SessionData, IncompleteSessionNeedsAllowIncomplete) {
  const std::string mf = t_ / "data/S1/session.json";
  session::Manifest m = session::ReadManifest(mf);
  ASSERT_TRUE(m.complete);
  m.complete = false;
  session::WriteManifest(mf, m);
  ExpectRefused(Experiment(),
                {mf + ": the session is not complete (2 measurement run(s) recorded)", "--allow-incomplete"});
  const auto r = Experiment("--allow-incomplete");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(ReadFile(t_ / "results/report.md").find("S1: session not complete"), std::string::npos);
}

// The session's flags reach the unit through ExperimentOptions::read_session
// (here a reader of the caller's own, as the command's is built on
// session::ReadManifest): a synthetic stick is marked in summary.csv.
TEST(SessionFlags, SyntheticStickFlagsTheUnit) {
  TempDir t;
  const std::string dir = t / "data/S1/k1-w0.5";
  fs::create_directories(dir);
  const auto sim = RunCybercue("simulate --condition k1-w0.5 --out " + dir + "/rep1.csv");
  ASSERT_EQ(sim.exit_code, 0) << sim.out;
  WriteFile(t / "plan.yaml", "conditions: [k1-w0.5]\ndata: data\n");
  ExperimentOptions o;
  o.plan_file = t / "plan.yaml";
  o.out_dir = t / "out";
  o.jobs = 1;
  o.read_session = [&](const std::string& subject_dir) -> std::optional<SessionRecord> {
    SessionRecord r;
    r.manifest = subject_dir + "/session.json";
    r.complete = true;
    r.config_file = config::DefaultTaskFile();
    r.config_hash = HashFileFnv1a64(r.config_file);
    r.measurement.push_back({"k1-w0.5", 1, {"k1-w0.5/rep1.csv"}});
    r.flags["k1-w0.5"] = {kFlagSyntheticStick};
    return r;
  };
  const auto res = RunExperiment(o);
  ASSERT_EQ(res.units.size(), 1u);
  EXPECT_EQ(res.sessions.sessions, 1);
  const auto rows = ReadSummaryCsv(t / "out/summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].flags, std::vector<std::string>{kFlagSyntheticStick});
  EXPECT_NE(ReadFile(t / "out/report.md").find("(synthetic stick)"), std::string::npos);
}

// The manifest's hash and the experiment's are the same function of the bytes.
TEST(SessionHash, EqualsTheSessionsHash) {
  TempDir t;
  WriteFile(t / "a.yaml", "stick_gain: 2\n");
  EXPECT_EQ(HashFileFnv1a64(t / "a.yaml"), session::HashFile(t / "a.yaml"));
}

}  // namespace
}  // namespace cybercue::experiment
