#pragma once
// Conditions a live stick for the tick: rejects NaN/Inf samples (holding the
// last valid value), and when no valid sample has arrived for stale_timeout
// fades u linearly to 0 over fade_time and flags the stick stale. A fresh
// valid sample ends the stale state at once.
#include <cstdint>

#include "cybercue/rt/latest_sample.h"
#include "cybercue/task/stick_source.h"

namespace cybercue::rt {

struct StickGuardParams {
  double stale_timeout = 0.100;  // s without a valid sample before fading
  double fade_time = 0.5;        // s from the held value to 0
};

struct StickGuardCounts {
  int64_t received = 0;      // new samples seen by the tick
  int64_t rejected = 0;      // NaN/Inf samples rejected
  int64_t stale_events = 0;  // times the stick went stale
  int64_t stale_ticks = 0;   // ticks spent stale
  int64_t missed_reads = 0;  // seqlock reads that gave up (writer busy)
};

class StickGuard {
 public:
  explicit StickGuard(const StickGuardParams& p = {});
  void Reset(int64_t now_ns) noexcept;

  // Feeds the latest sample as read at now_ns and returns u (rad).
  // Runs in the tick: no allocation, no locks, no blocking.
  double Update(const StickSample& latest, bool read_ok, int64_t now_ns) noexcept;

  bool stale() const noexcept { return stale_; }
  // A NaN/Inf sample arrived in the last Update.
  bool rejected_now() const noexcept { return rejected_now_; }
  const StickGuardCounts& counts() const noexcept { return counts_; }
  // Arrival time (CLOCK_MONOTONIC ns) of the sample behind the last output,
  // or -1 when the output is not from a fresh sample.
  int64_t last_arrival_ns() const noexcept { return last_arrival_ns_; }
  // The sender's utime of that sample (valid when last_arrival_ns() >= 0).
  int64_t last_utime() const noexcept { return last_utime_; }

 private:
  StickGuardParams p_;
  int64_t last_count_ = 0;
  int64_t last_valid_ns_ = 0;
  int64_t last_arrival_ns_ = -1;
  int64_t last_utime_ = 0;
  int64_t prev_now_ns_ = 0;
  double held_ = 0.0;     // last valid value
  double out_ = 0.0;      // last output
  double fade_rate_ = 0;  // rad/s while fading
  bool stale_ = false;
  bool rejected_now_ = false;
  StickGuardCounts counts_;
};

// A task::StickSource over a LatestSample slot fed by a receiver thread: what
// `cybercue host --stick lcm` flies with.
class LiveStick final : public task::StickSource {
 public:
  LiveStick(const LatestSample& slot, const StickGuardParams& p);
  void Reset() override;
  // Runs in the tick: no allocation, no locks, no blocking.
  double Next(const task::Observation& obs) noexcept override;
  const StickGuard& guard() const noexcept { return guard_; }

 private:
  const LatestSample& slot_;
  StickGuard guard_;
};

}  // namespace cybercue::rt
