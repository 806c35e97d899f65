// The host loop's writer thread (host_writer.h): drains the tick's queues,
// publishes and logs each tick's messages in a fixed order (setpoints first),
// and measures the latencies the timing report reads.
#include "host_writer.h"

#include "cybercue/transport/dds_publisher.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/motion_source.h"
#include "cybercue/units.h"

namespace cybercue::host::detail {

void Writer::Loop() {
  int64_t last_flush = rt::MonotonicNs();
  for (;;) {
    const uint32_t seen = wake_.load(std::memory_order_acquire);
    const bool done = done_.load(std::memory_order_acquire);
    StickLogRecord s;
    while (sticks_.Pop(s))
      if (log_) log_->Write(transport::kStickChannel, s.utime, s.data, s.size);
    TickRecord r;
    while (ticks_.Pop(r)) Handle(r);
    const int64_t now = rt::MonotonicNs();
    if (log_ && now - last_flush >= 20'000'000) {
      log_->Flush();
      last_flush = now;
    }
    if (done) break;
    wake_.wait(seen, std::memory_order_acquire);
  }
  if (log_) log_->Flush();
}

void Writer::Result(bool ok) {
  if (ok) {
    error_since_.store(-1, std::memory_order_release);
  } else {
    ++publish_errors_;
    if (error_since_.load(std::memory_order_relaxed) < 0)
      error_since_.store(rt::MonotonicNs(), std::memory_order_release);
  }
}

// DDS write failures count apart and, like LCM's, fault when they last
// (their own unbroken run: a working LCM does not hide a failing DDS).
void Writer::DdsResult(bool ok) {
  if (ok) {
    dds_error_since_.store(-1, std::memory_order_release);
  } else {
    ++dds_errors_;
    if (dds_error_since_.load(std::memory_order_relaxed) < 0)
      dds_error_since_.store(rt::MonotonicNs(), std::memory_order_release);
  }
}

void Writer::Emit(const char* channel, int64_t utime, const void* buf, int n) {
  if (n < 0) return;
  if (bus_) Result(bus_->PublishRaw(channel, buf, n) == 0);
  if (log_) log_->Write(channel, utime, buf, n);
}

// Setpoints first: they drive the platform, so nothing else is published
// before them. Then the latencies that end at their publish: wake ->
// published, and for a fresh stick arrival -> published (split into the wait
// for the tick and the processing after it) and sender stamp -> published.
void Writer::PublishSetpoints(const TickRecord& r, uint8_t* buf, int cap) {
  const auto& w = r.row;
  transport::SetpointsMsg sp;
  sp.utime = r.utime;
  sp.seq = r.seq;
  for (int i = 0; i < 3; ++i) {
    sp.pose[i] = w.pose[i];
    sp.pose[i + 3] = w.pose[i + 3] * kRadToDeg;
  }
  for (int i = 0; i < 6; ++i) sp.length[i] = w.legs[i];
  sp.status = r.status;
  sp.fault = r.fault;
  const int sp_n = transport::Encode(sp, buf, cap);
  if (sp_n >= 0 && bus_) Result(bus_->PublishRaw(transport::kSetpointsChannel, buf, sp_n) == 0);
  if (setpoints_sink_) Result(setpoints_sink_(sp));
  const int64_t published = rt::MonotonicNs();
  wake_to_publish_.Record(published - r.wake_ns);
  if (r.stick_arrival_ns >= 0) {
    const int64_t total = published - r.stick_arrival_ns;
    const int64_t read_from = std::max(r.wake_ns, r.stick_arrival_ns);
    arrival_to_publish_.Record(total);
    arrival_wait_.Record(read_from - r.stick_arrival_ns);
    arrival_processing_.Record(published - read_from);
    if (total > period_ns_ + 1'000'000) ++arrival_over_bound_;
  }
  if (r.stick_utime >= 0) stick_latency_.Record((rt::RealtimeUs() - r.stick_utime) * 1000);
  if (log_ && sp_n >= 0) log_->Write(transport::kSetpointsChannel, r.utime, buf, sp_n);
  if (dds_) DdsResult(dds_->Publish(sp));
}

// --motion: the run tick's motion (CYBERCUE_MOTION) and the simulator
// pilot's cue (CYBERCUE_MOTION_SIM); --platform-out: the bases' feedback.
void Writer::PublishMotion(const TickRecord& r, uint8_t* buf, int cap) {
  if (r.has_motion) {
    transport::AircraftMotionMsg m;
    m.utime = r.utime;
    m.seq = r.motion_k;
    m.t = r.motion_t;
    for (int i = 0; i < 3; ++i) {
      m.f[i] = r.motion[i];
      m.omega[i] = r.motion[i + 3];
    }
    Emit(transport::kMotionChannel, r.utime, buf, transport::Encode(m, buf, cap));
  }
  for (int64_t k = r.sim_from; k >= 0 && k <= r.sim_to; ++k) {
    transport::SimulatorMotionMsg m;
    m.utime = r.utime;
    m.seq = k;
    m.t = static_cast<double>(k) * r.sim_dt;
    for (int i = 0; i < 3; ++i) {
      m.f[i] = r.sim[i];
      m.omega[i] = r.sim[i + 3];
    }
    Emit(transport::kMotionSimChannel, r.utime, buf, transport::Encode(m, buf, cap));
  }
  for (int i = 0; i < r.n_base; ++i)
    Emit(transport::kPlatformFeedbackChannel, r.utime, buf, transport::Encode(r.base[i], buf, cap));
}

// The 1 Hz CYBERCUE_TIMING message: the running timing summary, every
// round(rate) records.
void Writer::PublishTiming(const TickRecord& r, uint8_t* buf, int cap) {
  timing_.Record(r.wake_latency_ns, r.prev_step_ns, r.prev_overrun, 0);
  if (++records_ % timing_every_ != 0) return;
  const auto s = timing_.Summary();
  transport::TimingMsg t;
  t.utime = rt::RealtimeUs();
  t.ticks = s.ticks;
  t.overruns = s.overruns;
  t.wake_latency_p50_us = s.wake_p50_us;
  t.wake_latency_p99_us = s.wake_p99_us;
  t.wake_latency_max_us = s.wake_max_us;
  t.step_time_p99_us = s.step_p99_us;
  Emit(transport::kTimingChannel, t.utime, buf, transport::Encode(t, buf, cap));
}

void Writer::Handle(const TickRecord& r) {
  handoff_.Record(rt::MonotonicNs() - r.pushed_ns);
  uint8_t buf[transport::kMaxEncoded];
  PublishSetpoints(r, buf, sizeof buf);
  PublishMotion(r, buf, sizeof buf);
  if (r.has_state) {
    const transport::StateMsg m = transport::ToStateMsg(r.row, r.utime, r.status, r.fault);
    Emit(transport::kStateChannel, r.utime, buf, transport::Encode(m, buf, sizeof buf));
    if (state_sink_) Result(state_sink_(m));
    if (dds_) DdsResult(dds_->Publish(m));
  }
  PublishTiming(r, buf, sizeof buf);
}

}  // namespace cybercue::host::detail
