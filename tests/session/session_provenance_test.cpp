// A human session's record of where each run's stick came from. This test
// process stands in for the cockpit inside a private network namespace: it
// publishes stick samples and the stick_info_t a cockpit sends (a device, its
// GUID, the profile's hash) over udpm://, and drives `cybercue session` (a
// child) through a stdin pipe: Enter starts a run, `a` aborts it after about
// a second, q quits. Checked: the aborted run's stick record names that
// device, GUID, profile hash and publisher; a cockpit whose profile differs
// from the protocol's stick_profile is said before the run and recorded as
// not matching; a publisher that never says who it is is refused; a run that
// completes on samples flagged synthetic is kept apart as "synthetic stick".
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <regex>
#include <thread>

#include "common/cli.h"
#include "host/host_test_util.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/session/manifest.h"
#include "cybercue/transport/lcm_bus.h"

extern char** environ;

namespace cybercue::session {
namespace {

namespace fs = std::filesystem;
using cybercue::testing::ReadFile;
using cybercue::testing::WriteFile;

constexpr auto kPatience = std::chrono::seconds(60);  // a hung session fails, it does not hang ctest
constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr int64_t kPublisher = 0x0123456789abcdefLL;
const std::string kGuid = "03000000c82d00000090000011010000";

// The cockpit stand-in: samples at 200 Hz, and (unless info is off) its
// stick_info_t at 4 Hz.
class FakeCockpit {
 public:
  FakeCockpit(std::string profile_file, std::string profile_hash, bool info)
      : bus_(kUrl), file_(std::move(profile_file)), hash_(std::move(profile_hash)), info_(info) {
    thread_ = std::thread([this] { Loop(); });
  }
  // From now on the samples carry stick_t FLAG_SYNTHETIC (same stream, so
  // the host keeps flying on them).
  void TurnSynthetic() { synthetic_.store(true); }
  ~FakeCockpit() {
    stop_.store(true);
    thread_.join();
  }

 private:
  void Loop() {
    int64_t seq = 0;
    while (!stop_.load()) {
      transport::StickMsg m;
      m.utime = rt::RealtimeUs();
      m.seq = seq;
      m.u = std::sin(0.01 * static_cast<double>(seq));
      m.publisher_id = kPublisher;
      m.session_nonce = 42;
      m.flags = synthetic_.load() ? transport::stick_flags::kSynthetic : 0;
      bus_.Publish(m);
      if (info_ && seq % 50 == 0) {
        transport::StickInfoMsg i;
        i.utime = m.utime;
        i.publisher_id = kPublisher;
        i.session_nonce = 42;
        i.source = transport::stick_source::kDevice;
        i.flags = transport::stick_info_flags::kConnected;
        i.publisher = "cybercue cockpit " + Version();
        i.device_name = "Thrustmaster T.16000M";
        i.device_guid = kGuid;
        i.profile_file = file_;
        i.profile_hash = hash_;
        bus_.Publish(i);
      }
      ++seq;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  transport::LcmBus bus_;
  std::string file_, hash_;
  bool info_;
  std::atomic<bool> stop_{false}, synthetic_{false};
  std::thread thread_;
};

struct Child {
  pid_t pid = -1;
  int in = -1;  // the session's stdin
  void Key(const char* k) const { ASSERT_GT(::write(in, k, std::strlen(k)), 0); }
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
  std::vector<char*> argv;
  std::string bin = CYBERCUE_BIN;
  argv.push_back(bin.data());
  std::vector<std::string> a = args;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  Child c;
  if (posix_spawn(&c.pid, CYBERCUE_BIN, &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  ::close(p[0]);
  c.in = p[1];
  return c;
}

bool WaitUntil(const std::function<bool()>& f) {
  const auto until = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::optional<Manifest> TryRead(const std::string& path) {
  try {
    if (fs::exists(path)) return ReadManifest(path);
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

int Finish(Child& c) {
  ::close(c.in);
  int st = 0;
  const bool ended = WaitUntil([&] { return waitpid(c.pid, &st, WNOHANG) == c.pid; });
  if (!ended) {
    kill(c.pid, SIGKILL);
    waitpid(c.pid, &st, 0);
    return -1;
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct Flight {
  std::string log;
  Manifest manifest;
  int rc = -1;
};

// One session: Enter, then `a` once the run flies for a second (or, with
// during_run, whatever it does instead, until a run is kept apart), then q.
// When refused is expected: Enter twice, q.
Flight Fly(const fs::path& dir, const std::string& subject, bool expect_run,
           const std::function<void()>& during_run = nullptr, const std::string& protocol = "p.yaml") {
  Flight f;
  f.log = (dir / (subject + ".log")).string();
  const std::string manifest = (dir / "data" / subject / "session.json").string();
  Child c = Spawn({"session", "--protocol", (dir / protocol).string(), "--subject", subject, "--data",
                   (dir / "data").string(), "--no-platform", "--lcm-url", kUrl, "--rt-priority", "0", "--no-mlock"},
                  f.log);
  EXPECT_GT(c.pid, 0);
  if (c.pid <= 0) return f;
  EXPECT_TRUE(WaitUntil([&] { return ReadFile(f.log).find("press Enter") != std::string::npos; })) << ReadFile(f.log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the stick and its info have arrived
  c.Key("\n");
  if (expect_run) {
    EXPECT_TRUE(WaitUntil([&] {
      const auto m = TryRead(manifest);
      return m && m->in_progress;
    })) << ReadFile(f.log);
    std::this_thread::sleep_for(std::chrono::seconds(1));
    if (during_run)
      during_run();
    else
      c.Key("a\n");
    EXPECT_TRUE(WaitUntil([&] {
      const auto m = TryRead(manifest);
      return m && !m->aborted.empty();
    })) << ReadFile(f.log);
    EXPECT_TRUE(WaitUntil([&] { return ReadFile(f.log).find(": aborted (") != std::string::npos; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  } else {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    c.Key("\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  c.Key("q\n");
  f.rc = Finish(c);
  if (auto m = TryRead(manifest)) f.manifest = *m;
  return f;
}

TEST(SessionProvenance, CockpitDeviceRecordedMismatchSaidUnidentifiedRefused) {
  ASSERT_TRUE(cybercue::testing::EnterPrivateNetns());
  cybercue::testing::ScratchDir t("session_provenance");
  const fs::path dir = fs::path(t / "x").parent_path();
  WriteFile(dir / "stick.yaml", "gain: 10\n");
  WriteFile(dir / "p.yaml",
            "conditions: [no-motion]\n"
            "training: {min_runs: 1, max_runs: 1, asymptote: {last: 2, change_pct: 5}}\n"
            "measurement_runs: 1\nrun_length_s: 90\nbreak_s: 0\ncountdown_s: 0.2\nscore_s: 0\n"
            "stick_profile: stick.yaml\n");
  const std::string hash = HashFile((dir / "stick.yaml").string());

  {  // The cockpit with the protocol's profile.
    FakeCockpit cockpit((dir / "stick.yaml").string(), hash, true);
    const Flight f = Fly(dir, "P1", true);
    EXPECT_EQ(f.rc, 0) << ReadFile(f.log);
    EXPECT_EQ(f.log.empty(), false);
    EXPECT_EQ(ReadFile(f.log).find("refused"), std::string::npos) << ReadFile(f.log);
    EXPECT_EQ(ReadFile(f.log).find("is not the protocol's stick_profile"), std::string::npos);
    ASSERT_EQ(f.manifest.aborted.size(), 1u) << ReadFile(f.log);
    const RunRecord& r = f.manifest.aborted[0].run;
    EXPECT_FALSE(r.synthetic_stick);
    ASSERT_TRUE(r.stick);
    EXPECT_EQ(r.stick->source, "device");
    EXPECT_EQ(r.stick->publisher_id, kPublisher);
    EXPECT_EQ(r.stick->session_nonce, 42);
    EXPECT_EQ(r.stick->publisher, "cybercue cockpit " + Version());
    EXPECT_EQ(r.stick->device_name, "Thrustmaster T.16000M");
    EXPECT_EQ(r.stick->device_guid, kGuid);
    EXPECT_EQ(r.stick->profile_hash, hash);
    EXPECT_EQ(r.stick->profile_matches_protocol, std::optional<bool>(true));
    EXPECT_GT(r.stick->samples, 50);  // 200 Hz for about a second
    EXPECT_EQ(r.stick->synthetic_samples, 0);
    EXPECT_EQ(r.stick->other_publishers, 0);
    // The manifest's JSON carries the 64-bit id exactly (as hex).
    EXPECT_NE(ReadFile((dir / "data/P1/session.json").string()).find("\"publisher_id\": \"0123456789abcdef\""),
              std::string::npos);
  }
  {  // A cockpit with another profile: said before the run, recorded.
    FakeCockpit cockpit("/lab/other-stick.yaml", "fnv1a64:00000000000000ff", true);
    const Flight f = Fly(dir, "P2", true);
    EXPECT_EQ(f.rc, 0) << ReadFile(f.log);
    const std::string log = ReadFile(f.log);
    const size_t warn = log.find(
        "warning: the cockpit's stick profile /lab/other-stick.yaml (fnv1a64:00000000000000ff) "
        "is not the protocol's stick_profile ");
    EXPECT_NE(warn, std::string::npos) << log;
    EXPECT_LT(warn, log.find(": running (")) << log;  // before the run
    ASSERT_EQ(f.manifest.aborted.size(), 1u) << log;
    ASSERT_TRUE(f.manifest.aborted[0].run.stick);
    EXPECT_EQ(f.manifest.aborted[0].run.stick->profile_matches_protocol, std::optional<bool>(false));
    EXPECT_EQ(f.manifest.aborted[0].run.stick->source, "device");
  }
  {  // Samples from a publisher that never says who it is: refused.
    FakeCockpit anonymous("", "", false);
    const Flight f = Fly(dir, "P3", false);
    EXPECT_EQ(f.rc, 0) << ReadFile(f.log);
    const std::string log = ReadFile(f.log);
    EXPECT_NE(log.find("refused: the stick on CYBERCUE_STICK (publisher 0123456789abcdef) is not a cockpit's device: "
                       "it sent no stick_info_t on CYBERCUE_STICK_INFO"),
              std::string::npos)
        << log;
    EXPECT_TRUE(f.manifest.runs.empty());
    EXPECT_TRUE(f.manifest.aborted.empty());
  }
  {  // A run that completes on samples flagged synthetic is kept apart, never
     // counted: 12 s runs of a config with a 10.24 s window (analysable).
    std::string cfg = ReadFile(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
    auto sub = [&](const std::string& from, const std::string& to) {
      const size_t i = cfg.find(from);
      ASSERT_NE(i, std::string::npos) << from;
      cfg.replace(i, from.size(), to);
    };
    const std::string cd = CYBERCUE_CONFIG_DIR;
    sub("duration_s: 90 ", "duration_s: 12 ");
    sub("measurement_window_s: 81.92 ", "measurement_window_s: 10.24 ");
    sub("base_period_s: 81.92 ", "base_period_s: 10.24 ");
    sub("[6, 13, 27, 41, 53, 73, 103, 139, 194, 229]", "[1, 2, 3, 5, 7, 9, 13, 17, 24, 29]");
    sub("[5, 11, 23, 37, 51, 71, 101, 137, 171, 226]", "[4, 6, 8, 10, 11, 12, 14, 16, 18, 28]");
    sub("criterion: criteria/", "criterion: " + cd + "/criteria/");
    sub("platform: platform/", "platform: " + cd + "/platform/");
    sub("no-motion: pilots/", "no-motion: " + cd + "/pilots/");
    sub("motion: pilots/", "motion: " + cd + "/pilots/");
    WriteFile(dir / "short.yaml", cfg);
    WriteFile(dir / "q.yaml", ReadFile(dir / "p.yaml") + "config: short.yaml\n");
    WriteFile(dir / "q.yaml",
              std::regex_replace(ReadFile(dir / "q.yaml"), std::regex("run_length_s: 90"), "run_length_s: 12"));
    FakeCockpit cockpit((dir / "stick.yaml").string(), hash, true);
    const Flight f = Fly(
        dir, "P4", true, [&] { cockpit.TurnSynthetic(); }, "q.yaml");
    EXPECT_EQ(f.rc, 0) << ReadFile(f.log);
    EXPECT_TRUE(f.manifest.runs.empty()) << ReadFile(f.log);
    ASSERT_EQ(f.manifest.aborted.size(), 1u) << ReadFile(f.log);
    const AbortRecord& a = f.manifest.aborted[0];
    EXPECT_EQ(a.reason, "synthetic stick");
    EXPECT_NE(a.detail.find("--allow-synthetic-stick"), std::string::npos) << a.detail;
    EXPECT_EQ(a.ticks, 1200);  // it completed
    ASSERT_TRUE(a.run.stick);
    EXPECT_EQ(a.run.stick->source, "synthetic");
    EXPECT_GT(a.run.stick->synthetic_samples, 0);
    EXPECT_TRUE(a.run.synthetic_stick);
  }
}

}  // namespace
}  // namespace cybercue::session
