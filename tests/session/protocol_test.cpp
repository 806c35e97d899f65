// Protocol loading and the session's bad-input list: each error is
// one line naming the file, line and key, the exit code is 1, and nothing is
// written in DIR.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "common/cli.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/session/protocol.h"

namespace cybercue::session {
namespace {

using cybercue::testing::CountLines;
using cybercue::testing::RunCybercue;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

const std::string kPilot = std::string(CYBERCUE_CONFIG_DIR) + "/pilots/motion.yaml";
constexpr double kPeriodTol = 1e-9;  // periods: n * 2 pi / T * T / 2 pi, rounding only

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size())) s.replace(i, from.size(), to);
  return s;
}

// The shipped experiment config with another run length and window (its
// relative paths made absolute, so it can live in a test's folder).
std::string ConfigWith(const std::string& duration, const std::string& window) {
  const std::string dir = CYBERCUE_CONFIG_DIR;
  std::string s = cybercue::testing::ReadFile(dir + "/roll-tracking.yaml");
  s = ReplaceAll(s, "duration_s: 90 ", "duration_s: " + duration + " ");
  s = ReplaceAll(s, "measurement_window_s: 81.92 ", "measurement_window_s: " + window + " ");
  s = ReplaceAll(s, "criterion: criteria/", "criterion: " + dir + "/criteria/");
  s = ReplaceAll(s, "platform: platform/", "platform: " + dir + "/platform/");
  s = ReplaceAll(s, ": pilots/", ": " + dir + "/pilots/");
  return s;
}

// A valid protocol; each case replaces one line.
std::string Valid() {
  return "conditions: [no-motion, one-to-one]\n"                                        // line 1
         "training: {min_runs: 2, max_runs: 3, asymptote: {last: 2, change_pct: 5}}\n"  // 2
         "measurement_runs: 2\n"                                                        // 3
         "run_length_s: 90\n"                                                           // 4
         "break_s: 20\n";                                                               // 5
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

TEST(Protocol, ShippedExampleIsTheSeedsDesign) {
  ProtocolOptions o;
  o.pilot = false;  // a human: its stick profile must load too
  const Protocol p = LoadProtocol(std::string(CYBERCUE_CONFIG_DIR) + "/protocols/seed-roll.yaml", o);
  EXPECT_EQ(p.conditions, (std::vector<std::string>{"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"}));
  EXPECT_TRUE(p.order.empty());
  EXPECT_EQ(p.training.min_runs, 5);
  EXPECT_EQ(p.training.max_runs, 8);
  EXPECT_EQ(p.training.last, 3);
  EXPECT_EQ(p.training.change_pct, 5.0);
  EXPECT_EQ(p.measurement_runs, 5);  // the seed's five measurement runs
  EXPECT_EQ(p.run_length_s, 90.0);   // and 90 s runs
  EXPECT_EQ(p.break_s, 20.0);
  EXPECT_EQ(p.countdown_s, 5.0);
  EXPECT_EQ(std::filesystem::path(p.stick_profile).lexically_normal(),
            std::filesystem::path(std::string(CYBERCUE_CONFIG_DIR) + "/sticks/example.yaml").lexically_normal());
  EXPECT_TRUE(p.blind);  // the subject must not learn the next motion condition
}

// The shipped rehearsal: short runs whose window `experiment` can identify.
// Checked against the window's definition directly: 2048 samples from
// t = 25 - 20.48 s, and every forcing sine n * 2 pi / 20.48 rad/s completes
// n whole periods in it.
TEST(Protocol, ShippedRehearsalIsShortAndAnalysable) {
  for (const bool pilot : {false, true}) {
    ProtocolOptions o;
    o.pilot = pilot;
    const Protocol p = LoadProtocol(std::string(CYBERCUE_CONFIG_DIR) + "/protocols/rehearsal-roll.yaml", o);
    EXPECT_EQ(p.conditions, (std::vector<std::string>{"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"}));
    EXPECT_EQ(p.run_length_s, 25.0);
    EXPECT_TRUE(p.blind);
    const config::TaskConfig cfg = config::LoadTaskConfig(p.config);
    EXPECT_EQ(cfg.task.duration, 25.0);
    const long window = std::lround(cfg.task.window / cfg.task.dt);
    EXPECT_EQ(window, 2048);
    EXPECT_GE(window, ident::Options{}.min_window_samples);
    auto all = cfg.task.target.omega;
    all.insert(all.end(), cfg.task.disturbance.omega.begin(), cfg.task.disturbance.omega.end());
    for (double w : all) {
      const double periods = w * cfg.task.window / (2.0 * std::numbers::pi);
      EXPECT_NEAR(periods, std::round(periods), kPeriodTol) << w;
      EXPECT_GE(std::round(periods), 1.0);
    }
  }
}

// Analysable run lengths with the shipped config (window from t = 8.08 s,
// forcing period 81.92 s): exactly those that put a whole number k >= 1 of
// forcing periods after t = 8.08 s, i.e. run = 8.08 + k * 81.92 s.
class RunLength : public ::testing::TestWithParam<std::pair<double, bool>> {};

TEST_P(RunLength, AnalysableExactlyForWholeForcingPeriods) {
  const auto [run, want] = GetParam();
  const config::TaskConfig cfg = config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  AnalysisWindow w;
  w.run_length_s = run;
  w.dt = cfg.task.dt;
  w.duration_s = cfg.task.duration;
  w.window_s = cfg.task.window;
  w.omega = cfg.task.target.omega;
  w.omega.insert(w.omega.end(), cfg.task.disturbance.omega.begin(), cfg.task.disturbance.omega.end());
  w.min_window_samples = ident::Options{}.min_window_samples;
  w.config_file = cfg.file;
  const double k = (run - 8.08) / 81.92;
  ASSERT_EQ(want, std::fabs(k - std::round(k)) < 1e-9 && std::round(k) >= 1) << "the case itself";
  EXPECT_EQ(WhyNotAnalysable(w).empty(), want) << WhyNotAnalysable(w);
}

INSTANTIATE_TEST_SUITE_P(Session, RunLength,
                         ::testing::Values(std::pair{90.0, true}, std::pair{171.92, true}, std::pair{253.84, true},
                                           std::pair{100.0, false}, std::pair{130.96, false}, std::pair{85.0, false},
                                           std::pair{89.99, false}));

TEST(Protocol, DefaultsAndPairConditions) {
  TempDir t;
  WriteFile(t / "p.yaml", Replace(Valid(), "[no-motion, one-to-one]", "[no-motion, k0.7-w0.3]") +
                              "order: [k0.7-w0.3, no-motion]\nsubject_index: 4\nseed: 9\n");
  ProtocolOptions o;
  o.pilot = true;
  const Protocol p = LoadProtocol(t / "p.yaml", o);
  EXPECT_EQ(p.order, (std::vector<std::string>{"k0.7-w0.3", "no-motion"}));
  EXPECT_EQ(*p.subject_index, 4);
  EXPECT_EQ(p.countdown_s, 5.0);  // default
  EXPECT_EQ(p.score_s, 5.0);
  EXPECT_EQ(p.seed, 9u);
  EXPECT_TRUE(p.stick_profile.empty());
}

struct Bad {
  const char* name;
  std::string protocol;  // file text
  std::string flags;     // beyond --protocol/--subject/--data
  std::string expect;    // substring of the one-line error
  std::string subject = "S1";
  std::string lcm = "memq://";
  std::string config = "";  // written as c.yaml next to p.yaml when not empty
};

void PrintTo(const Bad& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<Bad> {};

TEST_P(BadInput, OneLineAndNothingWritten) {
  const Bad& b = GetParam();
  TempDir t;
  WriteFile(t / "p.yaml", b.protocol);
  WriteFile(t / "s.yaml", "gain: -3\n");  // a stick profile with a bad value
  if (!b.config.empty()) WriteFile(t / "c.yaml", b.config);
  const std::string data = t / "data";
  const auto r = RunCybercue("session --protocol " + (t / "p.yaml") + " --subject " + b.subject + " --data " + data +
                             " --lcm-url " + b.lcm + " --rt-priority 0 --no-mlock " + b.flags + " </dev/null");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find(b.expect), std::string::npos) << "wanted '" << b.expect << "' in: " << r.out;
  EXPECT_FALSE(std::filesystem::exists(data)) << "wrote into DIR on bad input";
}

const std::string kPilotFlags = "--pilot " + kPilot + " --no-platform";

INSTANTIATE_TEST_SUITE_P(
    Session, BadInput,
    ::testing::Values(
        Bad{"UnknownKey", Valid() + "brake_s: 3\n", kPilotFlags, "p.yaml:6: key 'brake_s': unknown key"},
        Bad{"UnknownNestedKey", Replace(Valid(), "change_pct: 5}", "change_pct: 5, window: 3}"), kPilotFlags,
            "key 'training.asymptote.window'"},
        Bad{"UnknownCondition", Replace(Valid(), "one-to-one]", "one-to-two]"), kPilotFlags,
            "p.yaml:1: key 'conditions': unknown condition 'one-to-two'"},
        Bad{"OrderMissesACondition", Valid() + "order: [no-motion]\n", kPilotFlags,
            "p.yaml:6: key 'order': missing one-to-one; order must be a permutation"},
        Bad{"OrderHasAStranger", Valid() + "order: [no-motion, k1-w0.5]\n", kPilotFlags,
            "key 'order': 'k1-w0.5' is not in conditions"},
        Bad{"OrderRepeats", Valid() + "order: [no-motion, no-motion]\n", kPilotFlags,
            "key 'order': 'no-motion' listed twice"},
        Bad{"MinRunsZero", Replace(Valid(), "min_runs: 2", "min_runs: 0"), kPilotFlags,
            "p.yaml:2: key 'training.min_runs': value 0 is outside"},
        Bad{"MaxRunsZero", Replace(Valid(), "max_runs: 3", "max_runs: 0"), kPilotFlags,
            "key 'training.max_runs': value 0 is outside"},
        Bad{"MeasurementRunsZero", Replace(Valid(), "measurement_runs: 2", "measurement_runs: 0"), kPilotFlags,
            "p.yaml:3: key 'measurement_runs': value 0 is outside"},
        Bad{"MinAboveMax", Replace(Valid(), "min_runs: 2", "min_runs: 4"), kPilotFlags,
            "key 'training.min_runs': min_runs 4 is above max_runs 3"},
        Bad{"AsymptoteLongerThanTraining", Replace(Valid(), "last: 2", "last: 4"), kPilotFlags,
            "key 'training.asymptote.last': last 4 is above training.max_runs 3"},
        Bad{"StickProfileMissingWithAHuman", Valid(), "--no-platform", "key 'stick_profile': missing"},
        Bad{"StickProfileFileMissing", Valid() + "stick_profile: nope.yaml\n", "--no-platform",
            "key 'stick_profile': no such file"},
        Bad{"StickProfileBadValue", Valid() + "stick_profile: s.yaml\n", "--no-platform", "s.yaml:1: key 'gain'"},
        Bad{"RunShorterThanTheWindow", Replace(Valid(), "run_length_s: 90", "run_length_s: 30"), kPilotFlags,
            "p.yaml:4: key 'run_length_s': 30 s is shorter than the measurement window (81.92 s"},
        // Runs `experiment` could not identify fail here, before anyone flies
        // (--fast-clock: a protocol wrongly accepted completes at once and the
        // case fails on the exit code).
        Bad{.name = "RunsTooShortToIdentify",
            .protocol = Replace(Valid(), "run_length_s: 90", "run_length_s: 8") + "config: c.yaml\n",
            .flags = kPilotFlags + " --fast-clock",
            .expect = "p.yaml:4: key 'run_length_s': 8 s runs leave 512 samples in the measurement window (t = "
                      "2.88 .. 8 s: measurement_window_s 5.12 of ",
            .config = ConfigWith("8", "5.12")},
        Bad{.name = "RunsTooShortToIdentifySaysTheMinimum",
            .protocol = Replace(Valid(), "run_length_s: 90", "run_length_s: 8") + "config: c.yaml\n",
            .flags = kPilotFlags + " --fast-clock",
            .expect = "; the identifier needs at least 1024 (10.24 s at this rate)",
            .config = ConfigWith("8", "5.12")},
        Bad{.name = "WindowNotWholeForcingPeriods",
            .protocol = Replace(Valid(), "run_length_s: 90", "run_length_s: 12") + "config: c.yaml\n",
            .flags = kPilotFlags + " --fast-clock",
            .expect = "p.yaml:4: key 'run_length_s': 12 s runs give a measurement window of 10.24 s (t = 1.76 .. "
                      "12 s), which holds 0.75 periods of the forcing sine at ",
            .config = ConfigWith("12", "10.24")},
        Bad{"RunShorterThanTheConfigsRun", Replace(Valid(), "run_length_s: 90", "run_length_s: 85"),
            kPilotFlags + " --fast-clock",
            "p.yaml:4: key 'run_length_s': 85 s is shorter than the experiment config's run (duration_s 90 s in "},
        Bad{"RunLongerThanTheConfigsRun", Replace(Valid(), "run_length_s: 90", "run_length_s: 100"),
            kPilotFlags + " --fast-clock",
            "p.yaml:4: key 'run_length_s': 100 s runs give a measurement window of 91.92 s (t = 8.08 .. 100 s)"},
        Bad{"BlindNotABool", Valid() + "blind: maybe\n", kPilotFlags, "p.yaml:6: key 'blind'"},
        Bad{"RunNotWholeTicks", Replace(Valid(), "run_length_s: 90", "run_length_s: 90.005"), kPilotFlags,
            "key 'run_length_s': 90.005 s is not a whole number of ticks"},
        Bad{"FastClockWithAPlatform", Valid(), "--pilot " + kPilot + " --fast-clock",
            "--fast-clock: only with --pilot and --no-platform"},
        Bad{"FastClockWithAHuman", Valid() + "stick_profile: p.yaml\n", "--no-platform --fast-clock",
            "--fast-clock: only with --pilot and --no-platform"},
        Bad{"BadPilotFile", Valid(), "--pilot /nonexistent/pilot.yaml --no-platform", "/nonexistent/pilot.yaml"},
        Bad{"BadSubjectName", Valid(), kPilotFlags, "--subject '../S2'", "../S2"},
        Bad{"BadLcmUrl", Valid(), kPilotFlags, "--lcm-url nosuch://x", "S1", "nosuch://x"}),
    [](const ::testing::TestParamInfo<Bad>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace cybercue::session
