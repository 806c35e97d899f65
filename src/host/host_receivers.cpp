// The host loop's receiver threads (host_receivers.h).
#include "host_receivers.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cybercue/units.h"

namespace cybercue::host::detail {

void StickReceiver::Start(transport::StickInput& in) {
  in.SubscribeStick([this](const transport::StickMsg* m, const void* data, int size) { OnMessage(m, data, size); });
  thread_ = std::thread([this, &in] {
    while (!stop_.load(std::memory_order_relaxed))
      if (in.Handle(50) < 0) break;
  });
}

void StickReceiver::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void StickReceiver::OnMessage(const transport::StickMsg* m, const void* data, int size) {
  StickLock& lock = lock_;
  const int64_t arrival = rt::MonotonicNs();
  if (!m) {
    ++lock.undecodable;
  } else {
    if (!lock.locked) {
      lock.locked = true;
      lock.publisher_id = m->publisher_id;
      lock.nonce = m->session_nonce;
      lock.last_seq = m->seq - 1;
    }
    if (m->publisher_id != lock.publisher_id || m->session_nonce != lock.nonce || m->seq <= lock.last_seq) {
      // Another publisher, or a second seq stream under the same id.
      lock.foreign.fetch_add(1, std::memory_order_relaxed);
      const int64_t last = lock.foreign_last_ns.load(std::memory_order_relaxed);
      if (last < 0 || arrival - last > kForeignGapNs)
        lock.foreign_run_start_ns.store(arrival, std::memory_order_relaxed);
      lock.foreign_last_ns.store(arrival, std::memory_order_release);
    } else {
      lock.last_seq = m->seq;
      if (m->flags & transport::stick_flags::kInvalid) {
        // No device behind it: not written, so the tick sees the stick
        // go stale and fades it.
        ++lock.invalid;
        lock.invalid_last_ns.store(arrival, std::memory_order_release);
      } else {
        ++lock.received;
        if (!std::isfinite(m->u)) ++lock.nonfinite;  // the tick rejects it, holding the last valid
        slot_.Write({m->seq, m->utime, arrival, m->u * kDegToRad, lock.received});
      }
    }
  }
  StickLogRecord r;
  r.utime = rt::RealtimeUs();
  r.size = std::min<int>(size, transport::kMaxEncoded);
  std::memcpy(r.data, data, static_cast<size_t>(r.size));
  writer_.sticks().Push(r);
  writer_.Notify();
}

void MotionReceiver::Start(transport::MotionSource& src) {
  thread_ = std::thread([this, &src] { Loop(src); });
}

void MotionReceiver::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

// Decodes and checks every packet; hands valid samples to the tick.
void MotionReceiver::Loop(transport::MotionSource& src) {
  transport::MotionSample last;
  int64_t count = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    transport::MotionSample s;
    transport::PacketResult r = transport::PacketResult::kOk;
    uint32_t version = 0;
    const int got = src.Receive(50, &s, &r, &version);
    if (got < 0) break;
    if (got == 0) continue;
    ++counts_.packets;
    if (r != transport::PacketResult::kOk) {
      if (r == transport::PacketResult::kBadVersion) {
        ++counts_.bad_version;
        counts_.last_bad_version = version;
        bad_version_.store(version, std::memory_order_relaxed);
      } else if (r == transport::PacketResult::kBadSize) {
        ++counts_.bad_size;
      } else {
        ++counts_.not_mine;
      }
      rejected_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    const transport::SampleCheck c = transport::CheckSample(s, last);
    if (c != transport::SampleCheck::kOk) {
      if (c == transport::SampleCheck::kNonFinite)
        ++counts_.nonfinite;
      else if (c == transport::SampleCheck::kOutOfRange)
        ++counts_.out_of_range;
      else
        ++counts_.out_of_order;
      rejected_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    last = s;
    ++counts_.accepted;
    slot_.Write({++count, rt::MonotonicNs(), {s.fx, s.fy, s.fz, s.p, s.q, s.r}});
  }
}

}  // namespace cybercue::host::detail
