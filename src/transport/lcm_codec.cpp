#include "lcm_codec.h"

#include <cstring>

namespace cybercue::transport {

// The bit and enum constants of messages.h and motion_source.h equal those of
// the .lcm files.
static_assert(status::kLimited == cybercue::actuator_setpoints_t::STATUS_LIMITED);
static_assert(status::kStickStale == cybercue::actuator_setpoints_t::STATUS_STICK_STALE);
static_assert(status::kEngaging == cybercue::actuator_setpoints_t::STATUS_ENGAGING);
static_assert(status::kParking == cybercue::actuator_setpoints_t::STATUS_PARKING);
static_assert(status::kRunning == cybercue::actuator_setpoints_t::STATUS_RUNNING);
static_assert(status::kStickRejected == cybercue::actuator_setpoints_t::STATUS_STICK_REJECTED);
static_assert(status::kOverrun == cybercue::actuator_setpoints_t::STATUS_OVERRUN);
static_assert(status::kParked == cybercue::actuator_setpoints_t::STATUS_PARKED);
static_assert(status::kNoPlatform == cybercue::actuator_setpoints_t::STATUS_NO_PLATFORM);
static_assert(status::kFault == cybercue::actuator_setpoints_t::STATUS_FAULT);
static_assert(status::kFaulted == cybercue::actuator_setpoints_t::STATUS_FAULTED);
static_assert(status::kStickInvalid == cybercue::actuator_setpoints_t::STATUS_STICK_INVALID);
static_assert(status::kStickForeign == cybercue::actuator_setpoints_t::STATUS_STICK_FOREIGN);
static_assert(status::kMotionStale == cybercue::actuator_setpoints_t::STATUS_MOTION_STALE);
static_assert(status::kMotionRejected == cybercue::actuator_setpoints_t::STATUS_MOTION_REJECTED);
static_assert(motion_flags::kAttitude == cybercue::aircraft_motion_t::FLAG_ATTITUDE);
static_assert(stick_flags::kInvalid == cybercue::stick_t::FLAG_INVALID);
static_assert(stick_flags::kSynthetic == cybercue::stick_t::FLAG_SYNTHETIC);
static_assert(stick_source::kUnknown == cybercue::stick_info_t::SOURCE_UNKNOWN);
static_assert(stick_source::kDevice == cybercue::stick_info_t::SOURCE_DEVICE);
static_assert(stick_source::kSynthetic == cybercue::stick_info_t::SOURCE_SYNTHETIC);
static_assert(stick_info_flags::kConnected == cybercue::stick_info_t::FLAG_CONNECTED);
static_assert(session_flags::kBlind == cybercue::session_t::FLAG_BLIND);
static_assert(session_phase::kIdle == cybercue::session_t::PHASE_IDLE);
static_assert(session_phase::kWaiting == cybercue::session_t::PHASE_WAITING);
static_assert(session_phase::kCountdown == cybercue::session_t::PHASE_COUNTDOWN);
static_assert(session_phase::kRunning == cybercue::session_t::PHASE_RUNNING);
static_assert(session_phase::kScore == cybercue::session_t::PHASE_SCORE);
static_assert(session_phase::kBreak == cybercue::session_t::PHASE_BREAK);
static_assert(session_phase::kPaused == cybercue::session_t::PHASE_PAUSED);
static_assert(session_phase::kAborted == cybercue::session_t::PHASE_ABORTED);
static_assert(session_phase::kDone == cybercue::session_t::PHASE_DONE);
static_assert(session_kind::kTraining == cybercue::session_t::KIND_TRAINING);
static_assert(session_kind::kMeasurement == cybercue::session_t::KIND_MEASUREMENT);

namespace lcm_codec {

cybercue::stick_t ToLcm(const StickMsg& m) {
  cybercue::stick_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  o.u = m.u;
  o.publisher_id = m.publisher_id;
  o.session_nonce = m.session_nonce;
  o.flags = m.flags;
  return o;
}
void FromLcm(const cybercue::stick_t& o, StickMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  m.u = o.u;
  m.publisher_id = o.publisher_id;
  m.session_nonce = o.session_nonce;
  m.flags = o.flags;
}

cybercue::stick_info_t ToLcm(const StickInfoMsg& m) {
  cybercue::stick_info_t o;
  o.utime = m.utime;
  o.publisher_id = m.publisher_id;
  o.session_nonce = m.session_nonce;
  o.source = m.source;
  o.flags = m.flags;
  o.publisher = m.publisher;
  o.device_name = m.device_name;
  o.device_guid = m.device_guid;
  o.profile_file = m.profile_file;
  o.profile_hash = m.profile_hash;
  return o;
}
void FromLcm(const cybercue::stick_info_t& o, StickInfoMsg& m) {
  m.utime = o.utime;
  m.publisher_id = o.publisher_id;
  m.session_nonce = o.session_nonce;
  m.source = o.source;
  m.flags = o.flags;
  m.publisher = o.publisher;
  m.device_name = o.device_name;
  m.device_guid = o.device_guid;
  m.profile_file = o.profile_file;
  m.profile_hash = o.profile_hash;
}

cybercue::tracking_state_t ToLcm(const StateMsg& m) {
  cybercue::tracking_state_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  o.t = m.t;
  o.ft = m.ft;
  o.fd = m.fd;
  o.phi = m.phi;
  o.e = m.e;
  o.phi_w = m.phi_w;
  o.u = m.u;
  o.status = m.status;
  o.fault = m.fault;
  return o;
}
void FromLcm(const cybercue::tracking_state_t& o, StateMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  m.t = o.t;
  m.ft = o.ft;
  m.fd = o.fd;
  m.phi = o.phi;
  m.e = o.e;
  m.phi_w = o.phi_w;
  m.u = o.u;
  m.status = o.status;
  m.fault = o.fault;
}

cybercue::actuator_setpoints_t ToLcm(const SetpointsMsg& m) {
  cybercue::actuator_setpoints_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  for (int i = 0; i < 6; ++i) {
    o.pose[i] = m.pose[i];
    o.length[i] = m.length[i];
  }
  o.status = m.status;
  o.fault = m.fault;
  return o;
}
void FromLcm(const cybercue::actuator_setpoints_t& o, SetpointsMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  for (int i = 0; i < 6; ++i) {
    m.pose[i] = o.pose[i];
    m.length[i] = o.length[i];
  }
  m.status = o.status;
  m.fault = o.fault;
}

cybercue::loop_timing_t ToLcm(const TimingMsg& m) {
  cybercue::loop_timing_t o;
  o.utime = m.utime;
  o.ticks = m.ticks;
  o.overruns = m.overruns;
  o.wake_latency_p50_us = m.wake_latency_p50_us;
  o.wake_latency_p99_us = m.wake_latency_p99_us;
  o.wake_latency_max_us = m.wake_latency_max_us;
  o.step_time_p99_us = m.step_time_p99_us;
  return o;
}
void FromLcm(const cybercue::loop_timing_t& o, TimingMsg& m) {
  m.utime = o.utime;
  m.ticks = o.ticks;
  m.overruns = o.overruns;
  m.wake_latency_p50_us = o.wake_latency_p50_us;
  m.wake_latency_p99_us = o.wake_latency_p99_us;
  m.wake_latency_max_us = o.wake_latency_max_us;
  m.step_time_p99_us = o.step_time_p99_us;
}

cybercue::session_t ToLcm(const SessionMsg& m) {
  cybercue::session_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  o.phase = m.phase;
  o.subject = m.subject;
  o.condition = m.condition;
  o.kind = m.kind;
  o.run = m.run;
  o.runs = m.runs;
  o.countdown_s = m.countdown_s;
  o.score = m.score;
  o.text = m.text.substr(0, kSessionTextMax);
  o.session_id = m.session_id;
  o.flags = m.flags;
  return o;
}
void FromLcm(const cybercue::session_t& o, SessionMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  m.phase = o.phase;
  m.subject = o.subject;
  m.condition = o.condition;
  m.kind = o.kind;
  m.run = o.run;
  m.runs = o.runs;
  m.countdown_s = o.countdown_s;
  m.score = o.score;
  m.text = o.text;
  m.session_id = o.session_id;
  m.flags = o.flags;
}

cybercue::aircraft_motion_t ToLcm(const AircraftMotionMsg& m) {
  cybercue::aircraft_motion_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  o.t = m.t;
  for (int i = 0; i < 3; ++i) {
    o.f[i] = m.f[i];
    o.omega[i] = m.omega[i];
    o.euler[i] = m.euler[i];
  }
  o.flags = m.flags;
  return o;
}
void FromLcm(const cybercue::aircraft_motion_t& o, AircraftMotionMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  m.t = o.t;
  for (int i = 0; i < 3; ++i) {
    m.f[i] = o.f[i];
    m.omega[i] = o.omega[i];
    m.euler[i] = o.euler[i];
  }
  m.flags = o.flags;
}

cybercue::simulator_motion_t ToLcm(const SimulatorMotionMsg& m) {
  cybercue::simulator_motion_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  o.t = m.t;
  for (int i = 0; i < 3; ++i) {
    o.f[i] = m.f[i];
    o.omega[i] = m.omega[i];
  }
  return o;
}
void FromLcm(const cybercue::simulator_motion_t& o, SimulatorMotionMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  m.t = o.t;
  for (int i = 0; i < 3; ++i) {
    m.f[i] = o.f[i];
    m.omega[i] = o.omega[i];
  }
}

namespace {
int32_t AsI32(uint32_t v) {
  int32_t o;
  std::memcpy(&o, &v, sizeof o);
  return o;
}
uint32_t AsU32(int32_t v) {
  uint32_t o;
  std::memcpy(&o, &v, sizeof o);
  return o;
}
}  // namespace

cybercue::platform_feedback_t ToLcm(const PlatformFeedbackMsg& m) {
  cybercue::platform_feedback_t o;
  o.utime = m.utime;
  o.seq = m.seq;
  o.arrival_utime = m.arrival_utime;
  o.output = m.output;
  o.state = m.state;
  o.state_word = AsI32(m.state_word);
  o.fault_word = AsI32(m.fault_word);
  o.io_word = AsI32(m.io_word);
  for (int i = 0; i < 6; ++i) {
    o.pose[i] = m.pose[i];
    o.dof[i] = m.dof[i];
  }
  o.driver_state = m.driver_state;
  o.driver_fault = m.driver_fault;
  return o;
}
void FromLcm(const cybercue::platform_feedback_t& o, PlatformFeedbackMsg& m) {
  m.utime = o.utime;
  m.seq = o.seq;
  m.arrival_utime = o.arrival_utime;
  m.output = o.output;
  m.state = o.state;
  m.state_word = AsU32(o.state_word);
  m.fault_word = AsU32(o.fault_word);
  m.io_word = AsU32(o.io_word);
  for (int i = 0; i < 6; ++i) {
    m.pose[i] = o.pose[i];
    m.dof[i] = o.dof[i];
  }
  m.driver_state = o.driver_state;
  m.driver_fault = o.driver_fault;
}

}  // namespace lcm_codec

namespace {

// Encoded size, or -1 when buf is too small (the generated encode() checks).
template <typename M>
int EncodeAs(const M& m, void* buf, int size) {
  const auto l = lcm_codec::ToLcm(m);
  const int n = l.getEncodedSize();
  if (n > size) return -1;
  return l.encode(buf, 0, size) == n ? n : -1;
}
// False when the bytes are not the type L (its fingerprint differs) or short.
template <typename L, typename M>
bool DecodeAs(const void* buf, int size, M& m) {
  L l;
  if (l.decode(buf, 0, size) < 0) return false;
  lcm_codec::FromLcm(l, m);
  return true;
}

}  // namespace

int Encode(const StickMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const StateMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const SetpointsMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const TimingMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const SessionMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const AircraftMotionMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const SimulatorMotionMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
int Encode(const PlatformFeedbackMsg& m, void* b, int n) { return EncodeAs(m, b, n); }
bool Decode(const void* b, int n, StickMsg& m) { return DecodeAs<cybercue::stick_t>(b, n, m); }
bool Decode(const void* b, int n, StickInfoMsg& m) { return DecodeAs<cybercue::stick_info_t>(b, n, m); }
bool Decode(const void* b, int n, StateMsg& m) { return DecodeAs<cybercue::tracking_state_t>(b, n, m); }
bool Decode(const void* b, int n, SetpointsMsg& m) { return DecodeAs<cybercue::actuator_setpoints_t>(b, n, m); }
bool Decode(const void* b, int n, TimingMsg& m) { return DecodeAs<cybercue::loop_timing_t>(b, n, m); }
bool Decode(const void* b, int n, SessionMsg& m) { return DecodeAs<cybercue::session_t>(b, n, m); }
bool Decode(const void* b, int n, AircraftMotionMsg* m) { return DecodeAs<cybercue::aircraft_motion_t>(b, n, *m); }
bool Decode(const void* b, int n, SimulatorMotionMsg* m) { return DecodeAs<cybercue::simulator_motion_t>(b, n, *m); }
bool Decode(const void* b, int n, PlatformFeedbackMsg& m) { return DecodeAs<cybercue::platform_feedback_t>(b, n, m); }

}  // namespace cybercue::transport
