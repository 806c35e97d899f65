#pragma once
// Helpers for tests that run the cybercue executable: a scratch directory,
// shell scripts run inside a private loopback-only network namespace, and
// the host's LCM log or an lcm-logger capture decoded.
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"
#include "cybercue/transport/platform_feedback.h"

namespace cybercue::testing {

inline std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    dir_ = std::filesystem::temp_directory_path() / ("cybercue_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::string operator/(const std::string& f) const { return (dir_ / f).string(); }

 private:
  std::filesystem::path dir_;
};

// Runs `script` with bash inside `unshare -n` (only lo, multicast routed over
// it), via scripts/netns-run.sh. Returns bash's exit status. Fails the test
// loudly (never skips) when namespaces are not permitted.
inline int RunInNetns(const std::string& script, const std::string& script_file) {
  {
    std::ofstream f(script_file);
    f << "BIN=" << CYBERCUE_BIN << "\n" << script << "\n";
  }
  const std::string runner = std::string(CYBERCUE_CONFIG_DIR) + "/../scripts/netns-run.sh";
  if (std::system((runner + " true").c_str()) != 0) {
    ADD_FAILURE() << "a private network namespace is not permitted here (unshare -n as root, "
                     "unshare -rn otherwise); cross-process tests need one";
    return -1;
  }
  const std::string cmd = runner + " 'bash " + script_file + "'";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Moves this test process (the calling thread, and every thread and child it
// starts afterwards) into a private network namespace with only loopback,
// multicast routed over it: for tests that talk to a child process from
// in-process (a Fast DDS reader of the host). Call it first, before any thread
// exists. Fails the test loudly when not permitted.
inline bool EnterPrivateNetns() {
  // As root a network namespace is enough; otherwise a user namespace that
  // maps this user to root inside comes with it (like `unshare -rn`).
  const uid_t uid = geteuid();
  const gid_t gid = getegid();
  const int flags = uid == 0 ? CLONE_NEWNET : (CLONE_NEWUSER | CLONE_NEWNET);
  if (unshare(flags) != 0) {
    ADD_FAILURE() << "unshare(" << (uid == 0 ? "CLONE_NEWNET" : "CLONE_NEWUSER|CLONE_NEWNET")
                  << ") is not permitted here; cross-process tests need a private network namespace";
    return false;
  }
  if (uid != 0) {
    std::ofstream("/proc/self/setgroups") << "deny";
    std::ofstream("/proc/self/uid_map") << "0 " << uid << " 1";
    std::ofstream("/proc/self/gid_map") << "0 " << gid << " 1";
  }
  const int rc = std::system(
      "ip link set lo up && ip link set lo multicast on && "
      "ip route add 224.0.0.0/4 dev lo");
  if (rc != 0) ADD_FAILURE() << "cannot set up loopback in the private network namespace";
  return rc == 0;
}

// The Python venv with the foreign peers (cyclonedds, lcm) that
// scripts/install-deps.sh makes under the build directory: $CYBERCUE_PYTHON,
// or <build>/pyenv/bin/python next to <build>/bin/cybercue. Empty (and a
// test failure naming the fix) when it is missing.
inline std::string PeerPython() {
  if (const char* e = std::getenv("CYBERCUE_PYTHON"); e && *e) return e;
  const auto py = std::filesystem::path(CYBERCUE_BIN).parent_path().parent_path() / "pyenv" / "bin" / "python";
  if (std::filesystem::exists(py)) return py.string();
  ADD_FAILURE() << py << " is missing: run scripts/install-deps.sh "
                << std::filesystem::path(CYBERCUE_BIN).parent_path().parent_path()
                << " (a venv with cyclonedds and lcm from PyPI)";
  return {};
}

inline std::string ScriptsDir() { return std::string(CYBERCUE_CONFIG_DIR) + "/../scripts"; }

// Script lines that start lcm-logger on `file` in the background ($L) and
// return once it is running: it has opened its file (it does before it
// subscribes), plus a margin. A fixed sleep was not enough on a loaded machine
// (lcm-logger once took over 1 s to start), and a logger that subscribes late
// misses the first events the counts rely on. margin_s: seconds, for sleep.
inline std::string StartLcmLogger(const std::string& file, const std::string& options = "",
                                  const std::string& margin_s = "0.3") {
  // SCHED_FIFO 10 where allowed (below the host's real-time loop): the
  // logger stands in for a pilot station with a core of its own. A fast-clock
  // run floods the multicast group with state; a logger descheduled by a
  // loaded machine then lost a burst of session messages from its socket
  // buffer (3 in a row, once in a clean-clone CI run).
  return "$(chrt -f 10 true 2>/dev/null && echo chrt -f 10) lcm-logger -q " + options + (options.empty() ? "" : " ") +
         file + " & L=$!\n" + "for i in $(seq 200); do [ -e " + file + " ] && break; sleep 0.05; done\nsleep " +
         margin_s + "\n";
}

// Runs `script` with bash, no namespace (for runs that use memq:// and so
// send nothing anywhere).
inline int RunLocal(const std::string& script, const std::string& script_file) {
  {
    std::ofstream f(script_file);
    f << "BIN=" << CYBERCUE_BIN << "\n" << script << "\n";
  }
  const int rc = std::system(("bash " + script_file).c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct Decoded {
  std::vector<transport::StickMsg> stick;
  std::vector<transport::StateMsg> state;
  std::vector<transport::SetpointsMsg> setpoints;
  std::vector<transport::TimingMsg> timing;
  std::vector<transport::PlatformFeedbackMsg> platform;  // host --platform-out moog6dof2000e://
  std::vector<int64_t> stick_t, state_t, setpoints_t;    // log timestamps
  std::vector<transport::LogEvent> raw;
};

inline Decoded DecodeLog(const std::string& path) {
  Decoded d;
  d.raw = transport::ReadLcmLog(path);
  for (const auto& e : d.raw) {
    const int n = static_cast<int>(e.data.size());
    if (e.channel == transport::kStickChannel) {
      transport::StickMsg m;
      EXPECT_TRUE(transport::Decode(e.data.data(), n, m));
      d.stick.push_back(m);
      d.stick_t.push_back(e.utime);
    } else if (e.channel == transport::kStateChannel) {
      transport::StateMsg m;
      EXPECT_TRUE(transport::Decode(e.data.data(), n, m));
      d.state.push_back(m);
      d.state_t.push_back(e.utime);
    } else if (e.channel == transport::kSetpointsChannel) {
      transport::SetpointsMsg m;
      EXPECT_TRUE(transport::Decode(e.data.data(), n, m));
      d.setpoints.push_back(m);
      d.setpoints_t.push_back(e.utime);
    } else if (e.channel == transport::kTimingChannel) {
      transport::TimingMsg m;
      EXPECT_TRUE(transport::Decode(e.data.data(), n, m));
      d.timing.push_back(m);
    } else if (e.channel == transport::kPlatformFeedbackChannel) {
      transport::PlatformFeedbackMsg m;
      EXPECT_TRUE(transport::Decode(e.data.data(), n, m));
      d.platform.push_back(m);
    } else if (e.channel != "LCM_SELF_TEST" &&               // lcm-logger's udpm self test
               e.channel != transport::kStickInfoChannel) {  // the stick publisher's provenance
      ADD_FAILURE() << "unexpected channel " << e.channel;
    }
  }
  return d;
}

}  // namespace cybercue::testing
