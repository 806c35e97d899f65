#pragma once
// The fixed-step real-time loop: absolute deadlines on CLOCK_MONOTONIC
// (clock_nanosleep with TIMER_ABSTIME), so the period never drifts with the
// work done. When a step ends after the next deadline (an overrun) the loop
// skips to the first deadline still in the future -- it never bursts to catch
// up. Both `cybercue host` and `cybercue rt-probe` use it, with the same
// scheduling settings.
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <string>
#include <vector>

#include <time.h>

#include "cybercue/rt/timing_stats.h"

namespace cybercue::rt {

inline int64_t MonotonicNs() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
// Microseconds since the Unix epoch (the messages' utime).
inline int64_t RealtimeUs() noexcept {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000LL + ts.tv_nsec / 1000;
}

struct RtSettings {
  int fifo_priority = 80;   // SCHED_FIFO priority of the loop thread; 0 = leave SCHED_OTHER
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  int cpu = -1;             // pin the loop thread to this CPU; -1 = no pinning
  size_t prefault_stack_bytes = 256 * 1024;
};

// Applies the settings to the calling thread. Whatever is not permitted is
// reported in the returned warnings (one line each) and skipped; the caller
// prints them and goes on.
std::vector<std::string> ApplyRtSettings(const RtSettings& s);
// Puts another thread (a helper of the loop: writer, receiver) under
// SCHED_FIFO at `priority`; returns a warning line, empty on success.
std::string SetThreadFifo(unsigned long pthread_handle, int priority);
// True when the calling thread runs under SCHED_FIFO.
bool IsFifo();

struct TickInfo {
  int64_t k = 0;              // tick counter, 0, 1, 2, ...
  int64_t deadline_ns = 0;    // CLOCK_MONOTONIC deadline this tick woke for
  int64_t wake_ns = 0;        // when it actually woke
  bool prev_overrun = false;  // the previous tick overran
  int64_t prev_step_ns = 0;   // the previous tick's step time (0 for k = 0)
};

class RtLoop {
 public:
  // rate_hz in (0, 1000].
  explicit RtLoop(double rate_hz);

  int64_t period_ns() const noexcept { return period_ns_; }
  // Asks Run to return after the current tick. Async-signal-safe.
  void RequestStop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }
  const TimingStats& stats() const noexcept { return stats_; }

  // Runs tick(const TickInfo&) -> bool at every deadline until it returns
  // false, RequestStop() is called, or max_ticks ticks ran (< 0: no limit).
  // The first deadline is one period after the call.
  template <typename Tick>
  void Run(Tick&& tick, int64_t max_ticks = -1) {
    int64_t next = MonotonicNs() + period_ns_;
    bool prev_overrun = false;
    int64_t prev_step = 0;
    for (int64_t k = 0; max_ticks < 0 || k < max_ticks; ++k) {
      if (stop_requested()) break;
      SleepUntil(next);
      const int64_t wake = MonotonicNs();
      TickInfo info{k, next, wake, prev_overrun, prev_step};
      const bool go_on = tick(info);
      const int64_t done = MonotonicNs();
      next += period_ns_;
      int64_t skipped = 0;
      const bool overrun = done > next;
      if (overrun) {  // skip to the first deadline still ahead
        skipped = (done - next) / period_ns_ + 1;
        next += skipped * period_ns_;
      }
      stats_.Record(wake - info.deadline_ns, done - wake, overrun, skipped);
      prev_overrun = overrun;
      prev_step = done - wake;
      if (!go_on) break;
    }
  }

  // Sleeps until the absolute CLOCK_MONOTONIC time t_ns, resuming on EINTR.
  static void SleepUntil(int64_t t_ns) noexcept {
    timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }

 private:
  int64_t period_ns_;
  std::atomic<bool> stop_{false};
  TimingStats stats_;
};

}  // namespace cybercue::rt
