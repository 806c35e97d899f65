#pragma once
// The latest stick sample, handed from a receiver thread to the tick without
// locks: a single-writer seqlock. Write never blocks; Read retries only while
// a write is in progress (a few ns) and gives up after a bounded number of
// attempts, reporting failure, so the tick can never spin for long.
#include <atomic>
#include <cstdint>

namespace cybercue::rt {

struct StickSample {
  int64_t seq = -1;        // sender's sequence number; -1 = nothing received yet
  int64_t utime = 0;       // sender's timestamp, us since the Unix epoch
  int64_t arrival_ns = 0;  // CLOCK_MONOTONIC when the receiver got it
  double u = 0.0;          // as sent (rad), may be NaN/Inf: the tick rejects those
  int64_t count = 0;       // messages received so far (a new message changes it)
};

class LatestSample {
 public:
  // Writer (one thread only).
  void Write(const StickSample& s) noexcept {
    const uint64_t v = version_.load(std::memory_order_relaxed);
    version_.store(v + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    seq_.store(s.seq, std::memory_order_relaxed);
    utime_.store(s.utime, std::memory_order_relaxed);
    arrival_.store(s.arrival_ns, std::memory_order_relaxed);
    u_.store(s.u, std::memory_order_relaxed);
    count_.store(s.count, std::memory_order_relaxed);
    version_.store(v + 2, std::memory_order_release);
  }

  // Reader. Runs in the tick: no allocation, no locks, no blocking.
  bool Read(StickSample& out) const noexcept {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const uint64_t v0 = version_.load(std::memory_order_acquire);
      if (v0 & 1) continue;
      StickSample s;
      s.seq = seq_.load(std::memory_order_relaxed);
      s.utime = utime_.load(std::memory_order_relaxed);
      s.arrival_ns = arrival_.load(std::memory_order_relaxed);
      s.u = u_.load(std::memory_order_relaxed);
      s.count = count_.load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (version_.load(std::memory_order_relaxed) == v0) {
        out = s;
        return true;
      }
    }
    return false;
  }

 private:
  std::atomic<uint64_t> version_{0};
  std::atomic<int64_t> seq_{-1}, utime_{0}, arrival_{0}, count_{0};
  std::atomic<double> u_{0.0};
};

// The latest live aircraft motion sample (host --motion), handed from the
// motion receiver to the tick the same way: a single-writer seqlock.
struct MotionSlotSample {
  int64_t count = 0;                 // valid samples written so far (a new sample changes it)
  int64_t arrival_ns = 0;            // CLOCK_MONOTONIC when the receiver got it
  double m[6] = {0, 0, 0, 0, 0, 0};  // fx fy fz (m/s^2, total) p q r (rad/s)
};

class LatestMotion {
 public:
  // Writer (one thread only).
  void Write(const MotionSlotSample& s) noexcept {
    const uint64_t v = version_.load(std::memory_order_relaxed);
    version_.store(v + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    count_.store(s.count, std::memory_order_relaxed);
    arrival_.store(s.arrival_ns, std::memory_order_relaxed);
    for (int i = 0; i < 6; ++i) m_[i].store(s.m[i], std::memory_order_relaxed);
    version_.store(v + 2, std::memory_order_release);
  }

  // Reader. Runs in the tick: no allocation, no locks, no blocking (bounded
  // retries; false when a write kept it from a consistent copy).
  bool Read(MotionSlotSample& out) const noexcept {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const uint64_t v0 = version_.load(std::memory_order_acquire);
      if (v0 & 1) continue;
      MotionSlotSample s;
      s.count = count_.load(std::memory_order_relaxed);
      s.arrival_ns = arrival_.load(std::memory_order_relaxed);
      for (int i = 0; i < 6; ++i) s.m[i] = m_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (version_.load(std::memory_order_relaxed) == v0) {
        out = s;
        return true;
      }
    }
    return false;
  }

 private:
  std::atomic<uint64_t> version_{0};
  std::atomic<int64_t> count_{0}, arrival_{0};
  std::atomic<double> m_[6] = {};
};

}  // namespace cybercue::rt
