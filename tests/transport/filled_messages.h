#pragma once
// Message mirrors with every field set to a value no other field holds: the
// round trips of the codec tests compare what comes back with what went in,
// so a field copied into another, dropped, or narrowed (int64 -> int32,
// double -> float) fails. No value is zero (a dropped field would read
// back 0) or NaN, so == on the doubles is equality bit for bit. Integers use
// more than 32 bits, doubles all 52 bits of the mantissa, and both signs.
#include <cstdint>
#include <cstring>
#include <string>

#include "cybercue/transport/messages.h"
#include "cybercue/transport/motion_source.h"
#include "cybercue/transport/platform_feedback.h"

namespace cybercue::testing {

class Distinct {
 public:
  int64_t I64() {
    const int64_t n = Next();
    return Sign(n) * (0x0123'4567'89AB'CDEFLL + n * 0x0000'0101'0001'0001LL);
  }
  int32_t I32() {
    const int64_t n = Next();
    return static_cast<int32_t>(Sign(n) * (0x0102'0304 + n * 0x0001'0001));
  }
  uint32_t U32() { return 0x8000'0000u | static_cast<uint32_t>(Next() * 0x0101'0101u); }  // high bit set
  double F64() {
    const int64_t n = Next();
    const uint64_t mantissa = (static_cast<uint64_t>(n) * 0x0000'0123'4567'89ABull) & 0x000F'FFFF'FFFF'FFFFull;
    const uint64_t bits = (Sign(n) < 0 ? 0x8000'0000'0000'0000ull : 0) | 0x4010'0000'0000'0000ull | mantissa;
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  std::string Str() { return "field " + std::to_string(Next()) + " \xc3\xa9\t"; }

 private:
  int64_t Next() { return ++k_; }
  static int64_t Sign(int64_t n) { return n % 2 == 0 ? 1 : -1; }
  int64_t k_ = 0;
};

template <typename M>
M Filled();

template <>
inline transport::StickMsg Filled() {
  Distinct v;
  transport::StickMsg m;
  m.utime = v.I64(), m.seq = v.I64(), m.u = v.F64(), m.publisher_id = v.I64(), m.session_nonce = v.I64();
  m.flags = v.I32();
  return m;
}
template <>
inline transport::StickInfoMsg Filled() {
  Distinct v;
  transport::StickInfoMsg m;
  m.utime = v.I64(), m.publisher_id = v.I64(), m.session_nonce = v.I64(), m.source = v.I32(), m.flags = v.I32();
  m.publisher = v.Str(), m.device_name = v.Str(), m.device_guid = v.Str(), m.profile_file = v.Str();
  m.profile_hash = v.Str();
  return m;
}
template <>
inline transport::StateMsg Filled() {
  Distinct v;
  transport::StateMsg m;
  m.utime = v.I64(), m.seq = v.I64();
  m.t = v.F64(), m.ft = v.F64(), m.fd = v.F64(), m.phi = v.F64(), m.e = v.F64(), m.phi_w = v.F64(), m.u = v.F64();
  m.status = v.I32(), m.fault = v.I32();
  return m;
}
template <>
inline transport::SetpointsMsg Filled() {
  Distinct v;
  transport::SetpointsMsg m;
  m.utime = v.I64(), m.seq = v.I64();
  for (double& x : m.pose) x = v.F64();
  for (double& x : m.length) x = v.F64();
  m.status = v.I32(), m.fault = v.I32();
  return m;
}
template <>
inline transport::TimingMsg Filled() {
  Distinct v;
  transport::TimingMsg m;
  m.utime = v.I64(), m.ticks = v.I64(), m.overruns = v.I64();
  m.wake_latency_p50_us = v.F64(), m.wake_latency_p99_us = v.F64(), m.wake_latency_max_us = v.F64();
  m.step_time_p99_us = v.F64();
  return m;
}
template <>
inline transport::SessionMsg Filled() {
  Distinct v;
  transport::SessionMsg m;
  m.utime = v.I64(), m.seq = v.I64(), m.phase = v.I32(), m.subject = v.Str(), m.condition = v.Str();
  m.kind = v.I32(), m.run = v.I32(), m.runs = v.I32(), m.countdown_s = v.F64(), m.score = v.F64();
  m.text = v.Str();  // shorter than kSessionTextMax: kept whole
  m.session_id = v.I64(), m.flags = v.I32();
  return m;
}
template <>
inline transport::AircraftMotionMsg Filled() {
  Distinct v;
  transport::AircraftMotionMsg m;
  m.utime = v.I64(), m.seq = v.I64(), m.t = v.F64();
  for (double& x : m.f) x = v.F64();
  for (double& x : m.omega) x = v.F64();
  for (double& x : m.euler) x = v.F64();
  m.flags = v.I32();
  return m;
}
template <>
inline transport::SimulatorMotionMsg Filled() {
  Distinct v;
  transport::SimulatorMotionMsg m;
  m.utime = v.I64(), m.seq = v.I64(), m.t = v.F64();
  for (double& x : m.f) x = v.F64();
  for (double& x : m.omega) x = v.F64();
  return m;
}
template <>
inline transport::PlatformFeedbackMsg Filled() {
  Distinct v;
  transport::PlatformFeedbackMsg m;
  m.utime = v.I64(), m.seq = v.I64(), m.arrival_utime = v.I64(), m.output = v.I32(), m.state = v.I32();
  m.state_word = v.U32(), m.fault_word = v.U32(), m.io_word = v.U32();
  for (double& x : m.pose) x = v.F64();
  for (double& x : m.dof) x = v.F64();
  m.driver_state = v.I32(), m.driver_fault = v.I32();
  return m;
}

}  // namespace cybercue::testing
