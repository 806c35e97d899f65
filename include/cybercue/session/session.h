#pragma once
// `cybercue session`: one subject's experiment session (docs/session.md).
// Per condition, in the subject's order: training runs until the asymptote
// rule or max_runs, then the measurement runs. Each run is one host::RunHost
// (engage -> run -> park, a safe park on a fault), preceded by a countdown
// and followed by the score and a break, all shown to the pilot station over
// LCM (session_t on CYBERCUE_SESSION, 10 Hz and on every change).
//
// Threads: the session (this thread: waits, runs the host, writes files and
// the manifest), a publisher (session_t), and an operator-input reader (keys
// from input_fd, one per line: Enter start, p pause, a abort, q quit). None
// of them is in the host's tick; the host reads one atomic to stop.
#include <cstdio>
#include <string>
#include <vector>

#include "cybercue/rt/rt_loop.h"
#include "cybercue/session/protocol.h"

namespace cybercue::session {

inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct SessionOptions {
  std::string protocol;  // --protocol
  std::string subject;   // --subject: a folder name ([A-Za-z0-9._-], not starting with '.')
  std::string data;      // --data DIR
  std::string pilot;     // --pilot FILE: the simulated pilot flies; "" = a human in the cockpit
  std::string lcm_url = kDefaultLcmUrl;
  std::string config;        // --config: overrides the protocol's config
  std::string platform;      // --platform: overrides the protocol's platform
  bool no_platform = false;  // --no-platform
  bool fast_clock = false;   // --fast-clock: tests and dry runs only (needs pilot and no_platform)
  // --allow-synthetic-stick: a human session may fly a stick that is not a
  // cockpit's device (`cybercue stick`, an unidentified publisher); its runs
  // count, marked synthetic_stick in the manifest. Without it such a run is
  // refused (docs/session.md, "Provenance").
  bool allow_synthetic_stick = false;
  const rt::RtSettings* rt = nullptr;  // scheduling of the host loop; null: leave alone
  int input_fd = 0;                    // operator keys; -1: none
  std::FILE* console = stderr;
};

// Runs (or resumes) the session. Returns the exit code: 0 when the session is
// complete or the operator quit between runs, host::kFaultExitCode after a
// fault, 128 + N after signal N (the current run parked and recorded as
// interrupted). Throws InputError for bad input before anything is written.
int RunSession(const SessionOptions& o);

// SIGINT and SIGTERM stop the session: a run in progress parks and is recorded
// as interrupted; between runs the session ends at once.
void InstallStopSignals();

// The Latin-square row used when the protocol gives neither order nor
// subject_index: the index recorded in the subject's own manifest if it has
// one, else the smallest index not recorded by another subject's manifest in
// DIR (0, 1, 2, ... in the order subjects start; a removed subject's index is
// reused first).
int DefaultSubjectIndex(const std::string& data_dir, const std::string& subject);

// The subject's order: the protocol's order, else the Williams row of index.
std::vector<std::string> SubjectOrder(const Protocol& p, int subject_index);

}  // namespace cybercue::session
