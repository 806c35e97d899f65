// A human session driven through the operator's keys on stdin (a pipe), with
// no cockpit on the bus: Enter warns that no stick is seen, a second Enter
// starts the run anyway, `a` aborts it (the host parks,
// the run is kept apart as "operator abort", never counted), `q` ends the
// session resumably; a run flown with no stick at all ends in the host's
// stick-lost fault: recorded as "fault", exit code 3 (host::kFaultExitCode).
// Real-time clock (no --fast-clock with a human); --no-platform; memq://.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

#include "common/cli.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/session/manifest.h"

extern char** environ;

namespace cybercue::session {
namespace {

namespace fs = std::filesystem;
using cybercue::testing::ReadFile;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

constexpr auto kPatience = std::chrono::seconds(120);

struct Child {
  pid_t pid = -1;
  int in = -1;  // write end of the child's stdin
};

Child Spawn(const std::vector<std::string>& args, const std::string& log) {
  int p[2];
  if (pipe(p) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, p[0], 0);
  posix_spawn_file_actions_addclose(&fa, p[1]);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> a = args;
  std::string bin = CYBERCUE_BIN;
  std::vector<char*> argv{bin.data()};
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  Child c;
  if (posix_spawn(&c.pid, CYBERCUE_BIN, &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  close(p[0]);
  c.in = p[1];
  return c;
}

void Key(const Child& c, const char* line) { ASSERT_GT(write(c.in, line, strlen(line)), 0); }

// Waits until `pred(manifest)` holds; false if the child exits first.
template <class P>
bool WaitFor(const Child& c, const std::string& manifest, P pred) {
  const auto until = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < until) {
    try {
      if (fs::exists(manifest) && pred(ReadManifest(manifest))) return true;
    } catch (const std::exception&) {
    }
    int st;
    if (waitpid(c.pid, &st, WNOHANG) == c.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int WaitExit(const Child& c) {
  int st = 0;
  const auto until = std::chrono::steady_clock::now() + kPatience;
  while (waitpid(c.pid, &st, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &st, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(SessionOperator, AbortQuitAndStickFault) {
  TempDir t;
  WriteFile(t / "stick.yaml", "gain: 10  # the cockpit's stick profile (no cockpit runs here)\n");
  WriteFile(t / "p.yaml",
            "conditions: [one-to-one]\n"
            "training: {min_runs: 1, max_runs: 1, asymptote: {last: 2, change_pct: 5}}\n"
            "measurement_runs: 1\nrun_length_s: 90\nbreak_s: 0\ncountdown_s: 0\nscore_s: 0\n"
            "stick_profile: stick.yaml\n");
  const std::string manifest = t / "data/S1/session.json";
  const std::vector<std::string> args = {"session",       "--protocol", t / "p.yaml",    "--subject", "S1",
                                         "--data",        t / "data",   "--no-platform", "--lcm-url", "memq://",
                                         "--rt-priority", "0",          "--no-mlock"};
  const std::string log = t / "session.log";

  // Enter starts the run; `a` while it flies aborts it; `q` quits.
  Child c = Spawn(args, log);
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(WaitFor(c, manifest, [](const Manifest&) { return true; })) << ReadFile(log);
  // No cockpit: the first Enter only warns; the second starts anyway.
  Key(c, "\n");
  Key(c, "\n");
  ASSERT_TRUE(WaitFor(c, manifest, [](const Manifest& m) { return m.in_progress.has_value(); })) << ReadFile(log);
  // The run flies once its LCM log holds something; abort it then.
  ASSERT_TRUE(WaitFor(c, manifest, [&](const Manifest& m) {
    std::error_code ec;
    return m.in_progress && fs::file_size(t / ("data/S1/" + m.in_progress->files[0]), ec) > 0 && !ec;
  })) << ReadFile(log);
  Key(c, "a\n");
  ASSERT_TRUE(WaitFor(c, manifest, [](const Manifest& m) { return !m.aborted.empty(); })) << ReadFile(log);
  Key(c, "q\n");
  EXPECT_EQ(WaitExit(c), 0) << ReadFile(log);
  close(c.in);
  Manifest m = ReadManifest(manifest);
  ASSERT_EQ(m.aborted.size(), 1u);
  EXPECT_TRUE(m.runs.empty());
  EXPECT_FALSE(m.in_progress.has_value());
  EXPECT_EQ(m.mode, "human");
  const AbortRecord& a = m.aborted[0];
  EXPECT_EQ(a.reason, "operator abort");
  EXPECT_EQ(a.run.kind, kTraining);
  EXPECT_EQ(a.run.index, 1);
  EXPECT_FALSE(a.run.seed.has_value());  // no simulated remnant with a human
  EXPECT_GT(a.ticks, 0);
  EXPECT_LT(a.ticks, 9000);
  // Its partial run CSV (the ticks flown) and its log, apart in aborted/.
  ASSERT_EQ(a.run.files.size(), 2u);
  EXPECT_EQ(a.run.files[0], "one-to-one/aborted/run1-a1.csv");
  EXPECT_EQ(a.run.files[1], "one-to-one/aborted/run1-a1.lcm");
  EXPECT_EQ(io::ReadRunCsv(t / ("data/S1/" + a.run.files[0])).size(), static_cast<size_t>(a.ticks));
  EXPECT_FALSE(fs::exists(t / "data/S1/one-to-one/training/run1.csv"));
  EXPECT_NE(ReadFile(log).find("run the same command to resume"), std::string::npos);
  EXPECT_NE(ReadFile(log).find("no valid stick on CYBERCUE_STICK"), std::string::npos);

  // Resumed, Enter, and nobody at the stick: the host fades the stale stick,
  // then faults and parks; the session records it and exits 3.
  c = Spawn(args, log);
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(WaitFor(c, manifest, [](const Manifest&) { return true; }));
  Key(c, "\n");
  Key(c, "\n");
  EXPECT_EQ(WaitExit(c), host::kFaultExitCode) << ReadFile(log);
  close(c.in);
  m = ReadManifest(manifest);
  ASSERT_EQ(m.aborted.size(), 2u);
  EXPECT_EQ(m.aborted[1].reason, "fault");
  EXPECT_EQ(m.aborted[1].detail, host::FaultName(host::FaultCode::kStickLost));
  EXPECT_EQ(m.aborted[1].run.index, 1);  // the same run again: the abort did not count
  EXPECT_TRUE(m.runs.empty());
  EXPECT_FALSE(m.complete);
}

}  // namespace
}  // namespace cybercue::session
