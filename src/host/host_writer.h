#pragma once
// The host loop's writer thread (private to src/host): the tick hands each
// tick's record (TickRecord) and each received stick message (StickLogRecord)
// through SPSC queues to one thread that encodes, publishes (LCM, DDS, the
// test sinks), writes the LCM log, measures the stick -> setpoint latencies
// and publishes the 1 Hz CYBERCUE_TIMING message. Everything that may block
// or allocate happens here, never in the tick.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <thread>

#include "cybercue/host/host_loop.h"
#include "cybercue/host/platform_outputs.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/spsc_queue.h"
#include "cybercue/rt/timing_stats.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"
#include "cybercue/transport/platform_feedback.h"

namespace cybercue::host::detail {

// One tick's output, handed from the loop to the writer.
struct TickRecord {
  int64_t seq = 0;    // host tick counter (setpoints seq)
  int64_t utime = 0;  // us since the Unix epoch at wake
  int32_t status = 0;
  int32_t fault = 0;
  bool has_state = false;  // a run tick (publish CYBERCUE_STATE)
  bool prev_overrun = false;
  int64_t wake_latency_ns = 0;
  int64_t prev_step_ns = 0;
  int64_t stick_utime = -1;       // sender utime of a fresh stick used this tick
  int64_t stick_arrival_ns = -1;  // CLOCK_MONOTONIC arrival of that stick at the receiver
  int64_t wake_ns = 0;            // CLOCK_MONOTONIC wake of this tick
  int64_t pushed_ns = 0;          // CLOCK_MONOTONIC just before the hand-off to the writer
  task::RunRow row;
  // --motion: a run tick's motion as the chain used it (CYBERCUE_MOTION).
  bool has_motion = false;
  int64_t motion_k = 0;
  double motion_t = 0.0;
  double motion[6] = {0, 0, 0, 0, 0, 0};
  // --motion: the simulator pilot's cue (CYBERCUE_MOTION_SIM) of run ticks
  // sim_from..sim_to (one value; -1: none this tick).
  int64_t sim_from = -1, sim_to = -1;
  double sim_dt = 0.0;                 // s, the run tick (t = seq * sim_dt)
  double sim[6] = {0, 0, 0, 0, 0, 0};  // f m/s^2 (minus level 1 g), p q r rad/s
  // --platform-out: the base feedback packets the tick took (CYBERCUE_PLATFORM_FEEDBACK).
  int n_base = 0;
  transport::PlatformFeedbackMsg base[kMaxBases];
};

// A received stick message, raw, for the log.
struct StickLogRecord {
  int64_t utime = 0;
  int32_t size = 0;
  uint8_t data[transport::kMaxEncoded] = {};
};

// The writer thread: everything that may block or allocate.

class Writer {
 public:
  Writer(const HostIo& io, double rate_hz)
      : bus_(io.bus),
        log_(io.log),
        dds_(io.dds),
        setpoints_sink_(io.setpoints_sink),
        state_sink_(io.state_sink),
        timing_every_(std::max<int64_t>(1, std::llround(rate_hz))),
        period_ns_(std::llround(1e9 / rate_hz)) {}

  void Start() {
    thread_ = std::thread([this] { Loop(); });
  }
  unsigned long native_handle() { return thread_.native_handle(); }
  void Stop() {
    done_.store(true, std::memory_order_release);
    Notify();
    if (thread_.joinable()) thread_.join();
  }

  // Runs in the tick: no allocation, no locks, no blocking (a futex wake at
  // most).
  void Notify() noexcept {
    wake_.fetch_add(1, std::memory_order_release);
    wake_.notify_one();
  }
  rt::SpscQueue<TickRecord>& ticks() { return ticks_; }
  // Fast clock only (wait_ns > 0; the tick has no deadline then): retries a
  // push that found the queue full, waking the writer, for up to wait_ns.
  // No allocation or lock; it sleeps, which a real-time tick never does.
  bool PushWaiting(const TickRecord& rec, int64_t wait_ns) noexcept {
    const int64_t give_up = rt::MonotonicNs() + wait_ns;
    while (rt::MonotonicNs() < give_up) {
      Notify();
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      if (ticks_.Push(rec)) return true;
    }
    return false;
  }
  rt::SpscQueue<StickLogRecord>& sticks() { return sticks_; }
  // CLOCK_MONOTONIC of the first publish error of the current unbroken run
  // of errors, -1 when the last publish succeeded. Read by the tick: no
  // allocation, no locks.
  int64_t error_since_ns() const noexcept {
    const int64_t a = error_since_.load(std::memory_order_acquire);
    const int64_t b = dds_error_since_.load(std::memory_order_acquire);
    return a < 0 ? b : b < 0 ? a : std::min(a, b);
  }

  // Read after Stop().
  const rt::Histogram& stick_latency() const { return stick_latency_; }
  const rt::Histogram& arrival_to_publish() const { return arrival_to_publish_; }
  const rt::Histogram& arrival_wait() const { return arrival_wait_; }
  const rt::Histogram& arrival_processing() const { return arrival_processing_; }
  int64_t arrival_over_bound() const { return arrival_over_bound_; }
  const rt::Histogram& wake_to_publish() const { return wake_to_publish_; }
  const rt::Histogram& handoff() const { return handoff_; }
  int64_t publish_errors() const { return publish_errors_; }
  int64_t dds_errors() const { return dds_errors_; }

 private:
  void Loop();
  void Result(bool ok);
  void DdsResult(bool ok);
  void Emit(const char* channel, int64_t utime, const void* buf, int n);
  void Handle(const TickRecord& r);
  void PublishSetpoints(const TickRecord& r, uint8_t* buf, int cap);
  void PublishMotion(const TickRecord& r, uint8_t* buf, int cap);
  void PublishTiming(const TickRecord& r, uint8_t* buf, int cap);

  transport::LcmBus* bus_;
  transport::LcmLogWriter* log_;
  transport::DdsPublisher* dds_;
  std::function<bool(const transport::SetpointsMsg&)> setpoints_sink_;
  std::function<bool(const transport::StateMsg&)> state_sink_;
  const int64_t timing_every_;
  const int64_t period_ns_;
  rt::SpscQueue<TickRecord> ticks_{8192};
  rt::SpscQueue<StickLogRecord> sticks_{4096};
  std::atomic<uint32_t> wake_{0};
  std::atomic<bool> done_{false};
  std::atomic<int64_t> error_since_{-1}, dds_error_since_{-1};
  std::thread thread_;
  rt::TimingStats timing_;  // for the 1 Hz message (the exit summary is the loop's own)
  rt::Histogram stick_latency_;
  rt::Histogram arrival_to_publish_, arrival_wait_, arrival_processing_;
  rt::Histogram wake_to_publish_, handoff_;
  int64_t arrival_over_bound_ = 0;
  int64_t records_ = 0;
  int64_t publish_errors_ = 0, dds_errors_ = 0;
};

}  // namespace cybercue::host::detail
