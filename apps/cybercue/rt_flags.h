#pragma once
// Scheduling flags shared by `cybercue host` and `cybercue rt-probe`, so the
// probe measures exactly the settings the host runs with.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cybercue/rt/rt_loop.h"

namespace cybercue::app {

inline void AddRtFlags(CLI::App& sub, rt::RtSettings& s) {
  sub.add_option("--rt-priority", s.fifo_priority,
                 "SCHED_FIFO priority of the loop thread, 1..99; 0 keeps SCHED_OTHER (default 80)")
      ->check(CLI::Range(0, 99));
  sub.add_flag("!--no-mlock", s.lock_memory, "Do not mlockall() the process");
  sub.add_option("--cpu", s.cpu, "Pin the loop thread to this CPU (default: no pinning)")->check(CLI::Range(-1, 1023));
}

// Applies the settings to the calling thread; prints one warning line per
// refused setting and goes on.
inline void ApplyRtSettingsOrWarn(const rt::RtSettings& s, const char* who) {
  for (const auto& w : rt::ApplyRtSettings(s)) std::fprintf(stderr, "cybercue %s: warning: %s\n", who, w.c_str());
}

}  // namespace cybercue::app
