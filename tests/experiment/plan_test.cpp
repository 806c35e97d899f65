// Bad plans fail before any work: one-line error naming the file and key, exit
// 1, and no output folder. Runs the built executable.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/cli.h"

namespace {

namespace fs = std::filesystem;
using cybercue::testing::CountLines;
using cybercue::testing::RunCybercue;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

const char* kPilot =
    "{K_v: 1.8, T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10.0, zeta_nm: 0.25, "
    "remnant: {K_n: 0.005, T_n: 0.2}}";

std::string Subject(const std::string& name, const std::vector<std::string>& conds) {
  std::string s = "  " + name + ":\n";
  for (const auto& c : conds) s += "    " + c + ": " + kPilot + "\n";
  return s;
}

// Runs the plan text and expects a one-line error containing `what`.
void ExpectPlanError(const std::string& plan_text, const std::string& what,
                     const std::function<void(const TempDir&)>& setup = {}) {
  TempDir tmp;
  if (setup) setup(tmp);
  const std::string plan = tmp / "plan.yaml";
  WriteFile(plan, plan_text);
  const auto r = RunCybercue("experiment --plan " + plan + " --out " + (tmp / "out") + " --no-figures");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("cybercue: error: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(what), std::string::npos) << "expected '" << what << "' in: " << r.out;
  EXPECT_FALSE(fs::exists(tmp / "out")) << "work started despite the bad plan";
}

TEST(ExperimentPlan, UnknownCondition) {
  ExpectPlanError(
      "conditions: [no-motion, k2-fast]\nrepetitions: 1\nsubjects:\n" + Subject("S1", {"no-motion", "k2-fast"}),
      "plan.yaml:1: key 'conditions': unknown condition 'k2-fast'");
}

TEST(ExperimentPlan, SubjectMissingACondition) {
  ExpectPlanError("conditions: [no-motion, one-to-one]\nrepetitions: 1\nsubjects:\n" +
                      Subject("S1", {"no-motion", "one-to-one"}) + Subject("S2", {"no-motion"}),
                  "subject 'S2' has no pilot for condition 'one-to-one'");
}

TEST(ExperimentPlan, SubjectWithAConditionNotInThePlan) {
  ExpectPlanError("conditions: [no-motion]\nrepetitions: 1\nsubjects:\n" + Subject("S1", {"no-motion", "one-to-one"}),
                  "key 'subjects.S1.one-to-one': condition 'one-to-one' is not in conditions");
}

TEST(ExperimentPlan, UnknownKeys) {
  ExpectPlanError("conditions: [no-motion]\nrepetitions: 1\nrepetiton: 3\nsubjects:\n" + Subject("S1", {"no-motion"}),
                  "plan.yaml:3: key 'repetiton': unknown key");
  ExpectPlanError(
      "conditions: [no-motion]\nrepetitions: 1\nsubjects:\n  S1:\n    no-motion: "
      "{K_v: 1.8, T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10.0, "
      "zeta_nm: 0.25, gain: 3, remnant: {K_n: 0.005, T_n: 0.2}}\n",
      "key 'subjects.S1.no-motion.gain': unknown key");
}

TEST(ExperimentPlan, BadPilotValueNamesTheLine) {
  ExpectPlanError(
      "conditions: [no-motion]\nrepetitions: 1\nsubjects:\n  S1:\n    no-motion: "
      "{K_v: -1.8, T_L: 0.2, tau_v: 0.28, K_m: 2.0, tau_m: 0.18, omega_nm: 10.0, "
      "zeta_nm: 0.25, remnant: {K_n: 0.005, T_n: 0.2}}\n",
      "plan.yaml:5:");
}

TEST(ExperimentPlan, RepetitionsAndExclusiveSources) {
  ExpectPlanError("conditions: [no-motion]\nrepetitions: 0\nsubjects:\n" + Subject("S1", {"no-motion"}),
                  "key 'repetitions'");
  ExpectPlanError("conditions: [no-motion]\nrepetitions: 1\ndata: runs\nsubjects:\n" + Subject("S1", {"no-motion"}),
                  "exactly one of 'subjects' (simulated) and 'data' (recorded)");
}

TEST(ExperimentPlan, EmptyDataFolder) {
  ExpectPlanError("conditions: [no-motion]\ndata: runs\n", "empty data folder",
                  [](const TempDir& t) { fs::create_directories(t / "runs"); });
  ExpectPlanError("conditions: [no-motion]\ndata: nowhere\n", "no such folder");
}

TEST(ExperimentPlan, DataFolderMissingAConditionOrRuns) {
  ExpectPlanError("conditions: [no-motion, one-to-one]\ndata: runs\n",
                  "subject 'P1' has no folder for condition 'one-to-one'", [](const TempDir& t) {
                    fs::create_directories(t / "runs/P1/no-motion");
                    WriteFile(t / "runs/P1/no-motion/r1.csv", "t,ft,fd,phi,e,phi_w,u\n");
                  });
  ExpectPlanError("conditions: [no-motion]\ndata: runs\n", "no run files (*.csv or *.lcm)",
                  [](const TempDir& t) { fs::create_directories(t / "runs/P1/no-motion"); });
  ExpectPlanError("conditions: [no-motion]\ndata: runs\n", "not in conditions", [](const TempDir& t) {
    fs::create_directories(t / "runs/P1/no-motion");
    fs::create_directories(t / "runs/P1/k9-w9");
    WriteFile(t / "runs/P1/no-motion/r1.csv", "t\n");
  });
  ExpectPlanError("conditions: [no-motion]\nrepetitions: 2\ndata: runs\n", "holds 1 runs, repetitions is 2",
                  [](const TempDir& t) {
                    fs::create_directories(t / "runs/P1/no-motion");
                    WriteFile(t / "runs/P1/no-motion/r1.csv", "t\n");
                  });
}

TEST(ExperimentPlan, CsvAndLcmRunsAreNotMixedInOneFolder) {
  ExpectPlanError("conditions: [no-motion]\ndata: runs\n", "holds both run CSVs and .lcm host logs",
                  [](const TempDir& t) {
                    fs::create_directories(t / "runs/P1/no-motion");
                    WriteFile(t / "runs/P1/no-motion/run1.lcm", "x");
                    WriteFile(t / "runs/P1/no-motion/run2.csv", "t\n");
                  });
}

}  // namespace

namespace {

// `washouts: {<condition>: FILE}`: a chain flown in a condition in place of
// its Eq. (1) chain. Its errors come before any work, one line each.
TEST(ExperimentPlan, WashoutsErrors) {
  const std::string head = "conditions: [one-to-one]\nrepetitions: 1\nsubjects:\n" + Subject("S1", {"one-to-one"});
  ExpectPlanError(head + "washouts: {k1-w0.5: " CYBERCUE_CONFIG_DIR "/washout/classical.yaml}\n",
                  "key 'washouts.k1-w0.5': condition 'k1-w0.5' is not in conditions");
  ExpectPlanError(head + "washouts: {one-to-one: missing.yaml}\n", "no such washout file");
  ExpectPlanError(head + "washouts: {one-to-one: bad.yaml}\n", "bad.yaml", [](const TempDir& t) {
    WriteFile(t / "bad.yaml", "channels:\n  - {name: r, input: p, output: roll, blocks: [{type: nope}]}\n");
  });
  ExpectPlanError("conditions: [one-to-one]\ndata: runs\nwashouts: {one-to-one: " CYBERCUE_CONFIG_DIR
                  "/washout/classical.yaml}\n",
                  "only with simulated subjects", [](const TempDir& t) {
                    fs::create_directories(t / "runs/S1/one-to-one");
                    WriteFile(t / "runs/S1/one-to-one/a.csv", "t,ft,fd,phi,e,phi_w,u\n0,0,0,0,0,0,0\n");
                  });
}

}  // namespace

// A condition given as a map: its own keys are checked like every other, one
// line naming the file, line and key path.
TEST(ExperimentPlan, ConditionMapErrors) {
  auto plan = [](const std::string& cond) {
    return "repetitions: 1\nconditions:\n  - " + cond + "\nsubjects:\n" + Subject("S1", {"c"});
  };
  ExpectPlanError(plan("{name: c, washout: no-motion, element: {num: [1], den: [1, 0]}}"),
                  "plan.yaml:3: key 'conditions[0].element': unknown key");
  ExpectPlanError(plan("{name: c, controlled_element: {num: [1], den: [1, 0]}}"),
                  "key 'conditions[0].washout': missing required key");
  ExpectPlanError(plan("{name: c, washout: k9-fast}"), "key 'conditions[0].washout': unknown condition 'k9-fast'");
  ExpectPlanError(plan("{name: c, washout: no-motion, controlled_element: {num: [1], den: [1, 0], gain: 2}}"),
                  "key 'conditions[0].controlled_element.gain': unknown key");
  ExpectPlanError(plan("{name: c, washout: no-motion, controlled_element: {num: [2], den: [1]}}"),
                  "key 'conditions[0].controlled_element.den': the controlled element needs at least one state");
  ExpectPlanError(plan("{name: c, washout: no-motion, controlled_element: {num: [1, 0, 0], den: [1, 0]}}"),
                  "key 'conditions[0].controlled_element.num'");
  ExpectPlanError(plan("{name: c, washout: no-motion, display: {gain: 0}}"), "key 'conditions[0].display.gain'");
  ExpectPlanError(plan("{name: c, washout: no-motion, display: {mode: pursuit}}"),
                  "key 'conditions[0].display.mode': unknown key");
  ExpectPlanError(
      plan("{name: c, washout: no-motion, forcing: {target: {n: [6], amplitude_deg: [1], phase_rad: [0]}}}"),
      "key 'conditions[0].forcing.disturbance': missing required key");
  ExpectPlanError(
      "repetitions: 1\nconditions:\n  - {name: c, washout: no-motion}\n  - c\nsubjects:\n" + Subject("S1", {"c"}),
      "key 'conditions': condition 'c' listed twice");
  ExpectPlanError(plan("[no-motion]"), "key 'conditions': element 0 is neither a condition name nor a map");
}
