#pragma once
// The host loop's receiver threads (private to src/host). Each hands the
// tick its newest valid sample through a seqlock, so the tick reads without
// locks or allocation:
//   StickReceiver   CYBERCUE_STICK (LCM, or DDS through transport::StickInput)
//                   -> the lock onto one publisher and one seq stream ->
//                   rt::LatestSample; every raw message to the writer's log.
//   MotionReceiver  --motion packets -> decode and transport::CheckSample ->
//                   rt::LatestMotion; every rejection counted.
#include <atomic>
#include <cstdint>
#include <thread>

#include "cybercue/rt/latest_sample.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"
#include "cybercue/transport/motion_source.h"
#include "host_writer.h"

namespace cybercue::host::detail {

// Foreign stick samples closer together than this belong to one persisting
// stream.
inline constexpr int64_t kForeignGapNs = 250'000'000;

// The stick receiver's bookkeeping: it locks onto the first publisher
// (publisher_id, session_nonce) and one increasing seq stream; everything
// else is rejected and counted. Written by the receiver thread, read by the
// tick through atomics (the plain counters only after Stop()).
struct StickLock {
  bool locked = false;
  int64_t publisher_id = 0, nonce = 0, last_seq = 0;
  std::atomic<int64_t> foreign{0};                // rejected samples
  std::atomic<int64_t> foreign_run_start_ns{-1};  // start of the current foreign stream
  std::atomic<int64_t> foreign_last_ns{-1};       // last foreign arrival
  std::atomic<int64_t> invalid_last_ns{-1};       // last FLAG_INVALID arrival
  int64_t received = 0, nonfinite = 0, undecodable = 0, invalid = 0;
};

class StickReceiver {
 public:
  StickReceiver(rt::LatestSample& slot, Writer& writer) : slot_(slot), writer_(writer) {}
  ~StickReceiver() { Stop(); }
  // Subscribes to `in` and starts the thread that pumps it (50 ms polls).
  void Start(transport::StickInput& in);
  void Stop();
  bool running() const { return thread_.joinable(); }
  unsigned long native_handle() { return thread_.native_handle(); }
  const StickLock& lock() const { return lock_; }

 private:
  // One message (null: undecodable), on the receiver thread.
  void OnMessage(const transport::StickMsg* m, const void* data, int size);

  rt::LatestSample& slot_;
  Writer& writer_;
  StickLock lock_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class MotionReceiver {
 public:
  ~MotionReceiver() { Stop(); }
  void Start(transport::MotionSource& src);
  void Stop();
  bool running() const { return thread_.joinable(); }
  unsigned long native_handle() { return thread_.native_handle(); }
  rt::LatestMotion& slot() { return slot_; }
  // Read by the tick: no allocation, no locks.
  int64_t rejected() const noexcept { return rejected_.load(std::memory_order_relaxed); }
  int64_t bad_version() const noexcept { return bad_version_.load(std::memory_order_relaxed); }
  // The receiver's counts; read after Stop().
  const transport::MotionCounts& counts() const { return counts_; }

 private:
  void Loop(transport::MotionSource& src);

  rt::LatestMotion slot_;
  transport::MotionCounts counts_;
  std::atomic<int64_t> rejected_{0}, bad_version_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace cybercue::host::detail
