// End to end with the real executable (the session test): a whole
// session headless with the simulated pilot, 2 conditions x (2 training + 2
// measurement) runs of the seed's 90 s, killed with SIGKILL during a run after
// run 3 completed, resumed, stopped with SIGTERM during a later run, resumed
// to the end. Then: no run lost or duplicated, the interrupted runs kept apart,
// the manifest's content, every run CSV byte-equal to `cybercue simulate` with
// the manifest's seed, every LCM log one state message per tick, and the data
// folder through `cybercue experiment` identifying the pilot file's values.
//
// LCM: memq:// (each bus private to the process), so no network is touched.
// To kill *during* a run without a timed race, the test freezes the session
// with SIGSTOP once the manifest shows a run in progress, re-reads the
// manifest while it is frozen, and only then sends the signal; if the frozen
// state shows the run already finished, it lets it go on and tries the next.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "common/cli.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/session/latin_square.h"
#include "cybercue/session/manifest.h"
#include "cybercue/transport/lcm_bus.h"

extern char** environ;

namespace cybercue::session {
namespace {

namespace fs = std::filesystem;
using cybercue::testing::CountLines;
using cybercue::testing::ReadFile;
using cybercue::testing::RunCybercue;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

const std::string kPilot = std::string(CYBERCUE_CONFIG_DIR) + "/pilots/motion.yaml";
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr auto kPatience = std::chrono::seconds(300);  // a hung session fails, it does not hang ctest

pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv;
  std::string bin = CYBERCUE_BIN;
  argv.push_back(bin.data());
  std::vector<std::string> a = args;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, CYBERCUE_BIN, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

std::optional<Manifest> TryRead(const std::string& path) {
  try {
    if (fs::exists(path)) return ReadManifest(path);
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// True while the run in progress has begun writing its LCM log (the host is
// ticking) and not yet renamed it (the run is not saved).
bool Flying(const Manifest& m, const fs::path& subject_dir) {
  if (!m.in_progress || m.in_progress->files.empty()) return false;
  const fs::path part = subject_dir / m.in_progress->files[0];  // <stem>.lcm.part
  std::error_code ec;
  return part.extension() == ".part" && fs::file_size(part, ec) > 0 && !ec;
}

// Freezes `pid` while a run flies after at least `n` completed runs. Returns
// the manifest as it is while frozen, or nullopt if the process ended.
std::optional<Manifest> FreezeDuringRun(pid_t pid, const std::string& manifest, size_t n) {
  const fs::path sdir = fs::path(manifest).parent_path();
  const auto until = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < until) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) return std::nullopt;
    auto m = TryRead(manifest);
    if (m && m->runs.size() >= n && Flying(*m, sdir)) {
      kill(pid, SIGSTOP);
      waitpid(pid, &st, WUNTRACED);
      auto frozen = TryRead(manifest);
      if (frozen && frozen->runs.size() >= n && Flying(*frozen, sdir)) return frozen;
      kill(pid, SIGCONT);  // the run finished before the stop: try the next one
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  kill(pid, SIGKILL);
  return std::nullopt;
}

int WaitExit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 1000 + WTERMSIG(st);
  return -1;
}

std::string Key(const std::string& c, const std::string& kind, int index) {
  return c + "/" + kind + "/" + std::to_string(index);
}

std::set<std::string> FilesIn(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

struct Fixture {
  TempDir t;
  std::string protocol, data, manifest;
  std::vector<std::string> Args() const {
    return {"session", "--protocol",    protocol,       "--subject", "S1",      "--data",        data, "--pilot",
            kPilot,    "--no-platform", "--fast-clock", "--lcm-url", "memq://", "--rt-priority", "0",  "--no-mlock"};
  }
  std::string CommandLine() const {
    std::string s;
    for (const auto& a : Args()) s += a + " ";
    return s + "</dev/null";
  }
};

TEST(SessionEndToEnd, KilledResumedAndIdentified) {
  Fixture f;
  f.protocol = f.t / "protocol.yaml";
  f.data = f.t / "data";
  f.manifest = f.t / "data/S1/session.json";
  WriteFile(f.protocol,
            "conditions: [no-motion, one-to-one]\n"
            "training: {min_runs: 2, max_runs: 2, asymptote: {last: 2, change_pct: 5}}\n"
            "measurement_runs: 2\n"
            "run_length_s: 90\n"
            "break_s: 20\n");
  const std::string log = f.t / "session.log";

  // 1. Killed with SIGKILL while a run flies, after run 3 completed.
  pid_t pid = Spawn(f.Args(), log);
  ASSERT_GT(pid, 0);
  const auto frozen1 = FreezeDuringRun(pid, f.manifest, 3);
  ASSERT_TRUE(frozen1) << ReadFile(log);
  kill(pid, SIGKILL);
  kill(pid, SIGCONT);
  EXPECT_EQ(WaitExit(pid), 1000 + SIGKILL);
  const RunRecord killed = *frozen1->in_progress;
  const size_t done1 = frozen1->runs.size();
  EXPECT_GE(done1, 3u);
  EXPECT_LT(done1, 8u);

  // 2. Resumed, then SIGTERM while a later run flies: it parks, records the
  //    run as interrupted and exits 128 + 15.
  pid = Spawn(f.Args(), log);
  ASSERT_GT(pid, 0);
  const auto frozen2 = FreezeDuringRun(pid, f.manifest, done1 + 1);
  ASSERT_TRUE(frozen2) << ReadFile(log);
  const RunRecord termed = *frozen2->in_progress;
  kill(pid, SIGTERM);
  kill(pid, SIGCONT);
  EXPECT_EQ(WaitExit(pid), 128 + SIGTERM) << ReadFile(log);
  // The first resume moved the killed run apart before flying anything.
  ASSERT_FALSE(frozen2->aborted.empty());
  EXPECT_EQ(Key(frozen2->aborted[0].run.condition, frozen2->aborted[0].run.kind, frozen2->aborted[0].run.index),
            Key(killed.condition, killed.kind, killed.index));
  EXPECT_EQ(frozen2->aborted[0].reason, "interrupted");

  // 3. Resumed to the end.
  const auto r = RunCybercue(f.CommandLine());
  ASSERT_EQ(r.exit_code, 0) << r.out << ReadFile(log);
  EXPECT_NE(r.out.find("session complete: 8 runs"), std::string::npos) << r.out;

  const Manifest m = ReadManifest(f.manifest);
  EXPECT_TRUE(m.complete);
  EXPECT_FALSE(m.in_progress.has_value());
  EXPECT_EQ(m.cybercue_version, Version());
  EXPECT_EQ(m.mode, "pilot");
  EXPECT_EQ(m.subject, "S1");
  EXPECT_EQ(m.subject_index, 0);  // the first subject in DIR
  EXPECT_EQ(m.order_source, "latin_square");
  const std::vector<std::string> conds = {"no-motion", "one-to-one"};
  std::vector<std::string> want_order;
  for (int i : WilliamsRow(2, 0)) want_order.push_back(conds[static_cast<size_t>(i)]);
  EXPECT_EQ(m.order, want_order);
  std::map<std::string, std::string> hashes;
  for (const auto& h : m.inputs) hashes[h.role] = h.hash;
  EXPECT_EQ(hashes["protocol"], HashFile(f.protocol));
  EXPECT_EQ(hashes["pilot"], HashFile(kPilot));
  EXPECT_EQ(hashes["config"], HashFile(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml"));
  EXPECT_EQ(hashes["platform"], HashFile(std::string(CYBERCUE_CONFIG_DIR) + "/platform/simona.yaml"));

  // No run lost, none twice: exactly the 8 planned, in the subject's order,
  // training before measurement within a condition.
  std::vector<std::string> flown, want;
  for (const auto& c : m.order)
    for (const char* kind : {kTraining, kMeasurement})
      for (int i = 1; i <= 2; ++i) want.push_back(Key(c, kind, i));
  for (const auto& run : m.runs) flown.push_back(Key(run.condition, run.kind, run.index));
  EXPECT_EQ(flown, want);

  // The interrupted runs: kept apart, never counted; the SIGKILLed one first.
  ASSERT_GE(m.aborted.size(), 1u);
  EXPECT_EQ(Key(m.aborted[0].run.condition, m.aborted[0].run.kind, m.aborted[0].run.index),
            Key(killed.condition, killed.kind, killed.index));
  bool termed_seen = false;
  for (const auto& a : m.aborted) {
    std::printf("aborted: %s %s %d: %s (%s), %lld ticks, %zu file(s)\n", a.run.condition.c_str(), a.run.kind.c_str(),
                a.run.index, a.reason.c_str(), a.detail.c_str(), static_cast<long long>(a.ticks), a.run.files.size());
    EXPECT_EQ(a.reason, "interrupted");
    for (const auto& file : a.run.files) {
      EXPECT_EQ(file.rfind(a.run.condition + "/aborted/", 0), 0u) << file;
      EXPECT_TRUE(fs::exists(fs::path(f.data) / "S1" / file)) << file;
    }
    if (a.detail.find("signal") != std::string::npos &&
        Key(a.run.condition, a.run.kind, a.run.index) == Key(termed.condition, termed.kind, termed.index)) {
      termed_seen = true;
      EXPECT_GT(a.ticks, 0);  // it was flying
      EXPECT_LT(a.ticks, 9000);
    }
  }
  // SIGTERM arrives while the run is frozen mid-flight; it is recorded by the
  // process itself (the only way out of the frozen state that is not an
  // abort is a run whose last tick had already passed, which then counts).
  const bool termed_completed_first = std::any_of(frozen2->runs.begin(), frozen2->runs.end(), [&](const RunRecord& x) {
    return Key(x.condition, x.kind, x.index) == Key(termed.condition, termed.kind, termed.index);
  });
  EXPECT_FALSE(termed_completed_first);
  if (!termed_seen) std::printf("note: the SIGTERM landed after the frozen run's last tick; it completed\n");

  // The folders hold exactly the completed runs; aborted/ the rest.
  const fs::path sdir = fs::path(f.data) / "S1";
  std::set<std::string> top = FilesIn(sdir);
  EXPECT_EQ(top, (std::set<std::string>{"session.json", "no-motion", "one-to-one"}));
  for (const auto& c : m.order) {
    std::set<std::string> want_top = {"rep1.csv", "rep1.lcm", "rep2.csv", "rep2.lcm", "training"};
    if (fs::exists(sdir / c / "aborted")) want_top.insert("aborted");
    EXPECT_EQ(FilesIn(sdir / c), want_top) << c;
    EXPECT_EQ(FilesIn(sdir / c / "training"), (std::set<std::string>{"run1.csv", "run1.lcm", "run2.csv", "run2.lcm"}))
        << c;
  }
  EXPECT_TRUE(fs::exists(sdir / killed.condition / "aborted"));

  // Every completed run: the CSV is what `cybercue simulate` writes for this
  // pilot and the manifest's seed; the score is its RMS e; the log has one
  // state message per run tick.
  std::set<uint64_t> seeds;
  for (const auto& run : m.runs) {
    ASSERT_TRUE(run.seed.has_value());
    seeds.insert(*run.seed);
    EXPECT_LE(run.start_utc, run.end_utc);
    ASSERT_EQ(run.files.size(), 2u);
    const std::string csv = (sdir / run.files[0]).string();
    const std::string sim = f.t / "sim.csv";
    const auto s = RunCybercue("simulate --condition " + run.condition + " --pilot " + kPilot + " --seed " +
                               std::to_string(*run.seed) + " --out " + sim);
    ASSERT_EQ(s.exit_code, 0) << s.out;
    EXPECT_TRUE(ReadFile(csv) == ReadFile(sim)) << csv << " differs from simulate --seed " << *run.seed;
    const io::RunData d = io::ReadRunCsv(csv);
    ASSERT_EQ(d.size(), 9000u);  // 90 s at 100 Hz
    double se = 0;
    for (double e : d.e) se += e * e;
    EXPECT_NEAR(run.score, std::sqrt(se / d.size()) * kRadToDeg, 1e-9 * run.score) << csv;
    int states = 0;
    for (const auto& ev : transport::ReadLcmLog((sdir / run.files[1]).string()))
      states += ev.channel == transport::kStateChannel;
    EXPECT_EQ(states, 9000) << run.files[1];
  }
  EXPECT_EQ(seeds.size(), 8u);  // each run its own remnant seed

  // Running the finished session again changes nothing.
  const std::string before = ReadFile(f.manifest);
  const auto again = RunCybercue(f.CommandLine());
  EXPECT_EQ(again.exit_code, 0) << again.out;
  const Manifest m2 = ReadManifest(f.manifest);
  EXPECT_EQ(m2.runs.size(), 8u);
  EXPECT_EQ(m2.aborted.size(), m.aborted.size());

  // A changed protocol is refused in one line, and nothing changes.
  const std::string saved = ReadFile(f.manifest);
  WriteFile(f.protocol, ReadFile(f.protocol) + "countdown_s: 3\n");
  const auto changed = RunCybercue(f.CommandLine());
  EXPECT_EQ(changed.exit_code, 1) << changed.out;
  EXPECT_EQ(CountLines(changed.out), 1) << changed.out;
  EXPECT_NE(changed.out.find("the protocol file " + f.protocol + " changed since the session started"),
            std::string::npos)
      << changed.out;
  EXPECT_EQ(ReadFile(f.manifest), saved);

  // The data folder through `cybercue experiment` (data: DIR): the measurement
  // runs, averaged over the 2 repetitions and identified, give the pilot
  // file's parameters. Tolerances: 4 standard deviations of each estimate's
  // error measured over 12 master seeds of this same 2-condition, 2-repetition
  // session (docs/session.md): K_v sd 2.4 %, T_L 6.0 %, tau_v 1.7 %, K_m
  // 3.4 %, tau_m 2.8 %, omega_nm 1.3 %, zeta_nm 7.9 % of the true value.
  WriteFile(f.t / "plan.yaml", "conditions: [no-motion, one-to-one]\nrepetitions: 2\ndata: data\n");
  const auto e = RunCybercue("experiment --plan " + (f.t / "plan.yaml") + " --out " + (f.t / "exp") +
                             " --no-figures --progress 0");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  const std::string summary = ReadFile(f.t / "exp/summary.csv");
  std::stringstream ss(summary);
  std::string line;
  std::getline(ss, line);
  const auto header = SplitCsvLine(line);
  // Pilot file config/pilots/motion.yaml, and the relative tolerance.
  const std::map<std::string, std::pair<double, double>> truth = {
      {"K_v", {1.8, 0.10}},    {"T_L", {0.2, 0.24}},       {"tau_v", {0.28, 0.07}},  {"K_m", {2.0, 0.14}},
      {"tau_m", {0.18, 0.12}}, {"omega_nm", {10.0, 0.06}}, {"zeta_nm", {0.25, 0.32}}};
  int units = 0;
  while (std::getline(ss, line)) {
    const auto cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), header.size());
    ++units;
    const bool motion = cells[1] != "no-motion";
    for (size_t i = 0; i < header.size(); ++i) {
      const auto it = truth.find(header[i]);
      if (it == truth.end()) continue;
      if (!motion && (header[i] == "K_m" || header[i] == "tau_m")) {
        EXPECT_EQ(cells[i], "nan");  // the visual model has no motion channel
        continue;
      }
      const double v = std::stod(cells[i]), t = it->second.first;
      EXPECT_NEAR(v, t, it->second.second * t) << cells[1] << " " << header[i];
    }
  }
  EXPECT_EQ(units, 2);
}

// Training progress resumes: the asymptote rule sees the scores flown before
// the interruption. Killed after the first training run; a rule that always
// holds (spread of 2 positive scores < 200 %) must then stop at min_runs = 2,
// a rule that never holds must go on to max_runs = 4.
class TrainingResume : public ::testing::TestWithParam<std::pair<double, int>> {};

TEST_P(TrainingResume, AsymptoteSeesThePreviousScores) {
  const auto [change_pct, want_training] = GetParam();
  Fixture f;
  f.protocol = f.t / "protocol.yaml";
  f.data = f.t / "data";
  f.manifest = f.t / "data/S1/session.json";
  WriteFile(f.protocol,
            "conditions: [one-to-one]\n"
            "training: {min_runs: 2, max_runs: 4, asymptote: {last: 2, change_pct: " +
                std::to_string(change_pct) +
                "}}\n"
                "measurement_runs: 1\nrun_length_s: 90\nbreak_s: 0\n");
  const std::string log = f.t / "session.log";
  const pid_t pid = Spawn(f.Args(), log);
  ASSERT_GT(pid, 0);
  const auto frozen = FreezeDuringRun(pid, f.manifest, 1);
  ASSERT_TRUE(frozen) << ReadFile(log);
  kill(pid, SIGKILL);
  kill(pid, SIGCONT);
  WaitExit(pid);
  EXPECT_EQ(frozen->runs.size(), 1u);  // frozen during training run 2
  const auto r = RunCybercue(f.CommandLine());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Manifest m = ReadManifest(f.manifest);
  int training = 0, measurement = 0;
  for (const auto& run : m.runs) (run.kind == kTraining ? training : measurement)++;
  EXPECT_EQ(training, want_training);
  EXPECT_EQ(measurement, 1);
  EXPECT_EQ(m.aborted.size(), 1u);
  // How training ended is recorded: at max_runs without the rule holding is
  // flagged, an early stop on the rule is not.
  ASSERT_EQ(m.training.size(), 1u);
  EXPECT_EQ(m.training[0].condition, "one-to-one");
  EXPECT_EQ(m.training[0].runs, want_training);
  EXPECT_EQ(m.training[0].asymptote_reached, want_training == 2);
  EXPECT_EQ(m.training[0].max_runs_without_asymptote, want_training == 4);
}

INSTANTIATE_TEST_SUITE_P(Rules, TrainingResume, ::testing::Values(std::pair{300.0, 2}, std::pair{0.001, 4}));

// The shipped rehearsal (config/protocols/rehearsal-roll.yaml): a dry run of
// the whole protocol, then its data through `cybercue experiment` with the
// rehearsal's config. Every condition is identified, each parameter within
// 4 standard deviations of its error around the pilot file's value, measured
// over master seeds 1-12 of this same session (48 units, docs/session.md):
// K_v sd 6.4 %, T_L 16.6 %, tau_v 5.0 %, K_m 15.3 %, tau_m 8.6 %, omega_nm
// 3.6 %, zeta_nm 19.1 % of the true value.
TEST(SessionRehearsal, ShippedRehearsalIsFlownAndIdentified) {
  Fixture f;
  f.protocol = std::string(CYBERCUE_CONFIG_DIR) + "/protocols/rehearsal-roll.yaml";
  f.data = f.t / "data";
  f.manifest = f.t / "data/S1/session.json";
  const auto r = RunCybercue(f.CommandLine());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Manifest m = ReadManifest(f.manifest);
  ASSERT_TRUE(m.complete);
  EXPECT_TRUE(m.blind);
  int measurement = 0;
  for (const auto& run : m.runs) measurement += run.kind == kMeasurement;
  EXPECT_EQ(measurement, 8);  // 4 conditions x 2
  WriteFile(f.t / "plan.yaml", "conditions: [no-motion, k0.5-w0.5, k1-w0.5, one-to-one]\nrepetitions: 2\ndata: data\n");
  const auto e = RunCybercue("experiment --plan " + (f.t / "plan.yaml") + " --config " + CYBERCUE_CONFIG_DIR +
                             "/rehearsal-roll.yaml --out " + (f.t / "exp") + " --no-figures --progress 0");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  std::stringstream ss(ReadFile(f.t / "exp/summary.csv"));
  std::string line;
  std::getline(ss, line);
  const auto header = SplitCsvLine(line);
  // config/pilots/motion.yaml, and the relative tolerance.
  const std::map<std::string, std::pair<double, double>> truth = {
      {"K_v", {1.8, 0.26}},    {"T_L", {0.2, 0.67}},       {"tau_v", {0.28, 0.20}},  {"K_m", {2.0, 0.62}},
      {"tau_m", {0.18, 0.35}}, {"omega_nm", {10.0, 0.15}}, {"zeta_nm", {0.25, 0.77}}};
  int units = 0;
  while (std::getline(ss, line)) {
    const auto cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), header.size());
    ++units;
    const bool motion = cells[1] != "no-motion";
    for (size_t i = 0; i < header.size(); ++i) {
      const auto it = truth.find(header[i]);
      if (it == truth.end() || (!motion && (header[i] == "K_m" || header[i] == "tau_m"))) continue;
      const double v = std::stod(cells[i]), t = it->second.first;
      EXPECT_NEAR(v, t, it->second.second * t) << cells[1] << " " << header[i];
    }
  }
  EXPECT_EQ(units, 4);
}

}  // namespace
}  // namespace cybercue::session
