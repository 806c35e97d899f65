#include "lcm_codec.h"

#include "field_copy.h"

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
namespace {

using field_copy::Is;
using field_copy::kIn;
using field_copy::kOut;

// Each message's field list, written once for both directions: f(mirror
// field, LCM field), in the order of the .lcm file.
void Fields(Is<StickMsg> auto& m, Is<cybercue::stick_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.u, o.u), f(m.publisher_id, o.publisher_id);
  f(m.session_nonce, o.session_nonce), f(m.flags, o.flags);
}
void Fields(Is<StickInfoMsg> auto& m, Is<cybercue::stick_info_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.publisher_id, o.publisher_id), f(m.session_nonce, o.session_nonce);
  f(m.source, o.source), f(m.flags, o.flags), f(m.publisher, o.publisher), f(m.device_name, o.device_name);
  f(m.device_guid, o.device_guid), f(m.profile_file, o.profile_file), f(m.profile_hash, o.profile_hash);
}
void Fields(Is<StateMsg> auto& m, Is<cybercue::tracking_state_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.t, o.t), f(m.ft, o.ft), f(m.fd, o.fd), f(m.phi, o.phi);
  f(m.e, o.e), f(m.phi_w, o.phi_w), f(m.u, o.u), f(m.status, o.status), f(m.fault, o.fault);
}
void Fields(Is<SetpointsMsg> auto& m, Is<cybercue::actuator_setpoints_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.pose, o.pose), f(m.length, o.length);
  f(m.status, o.status), f(m.fault, o.fault);
}
void Fields(Is<TimingMsg> auto& m, Is<cybercue::loop_timing_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.ticks, o.ticks), f(m.overruns, o.overruns);
  f(m.wake_latency_p50_us, o.wake_latency_p50_us), f(m.wake_latency_p99_us, o.wake_latency_p99_us);
  f(m.wake_latency_max_us, o.wake_latency_max_us), f(m.step_time_p99_us, o.step_time_p99_us);
}
void Fields(Is<SessionMsg> auto& m, Is<cybercue::session_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.phase, o.phase), f(m.subject, o.subject);
  f(m.condition, o.condition), f(m.kind, o.kind), f(m.run, o.run), f(m.runs, o.runs);
  f(m.countdown_s, o.countdown_s), f(m.score, o.score), f(m.text, o.text), f(m.session_id, o.session_id);
  f(m.flags, o.flags);
}
void Fields(Is<AircraftMotionMsg> auto& m, Is<cybercue::aircraft_motion_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.t, o.t), f(m.f, o.f), f(m.omega, o.omega), f(m.euler, o.euler);
  f(m.flags, o.flags);
}
void Fields(Is<SimulatorMotionMsg> auto& m, Is<cybercue::simulator_motion_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.t, o.t), f(m.f, o.f), f(m.omega, o.omega);
}
void Fields(Is<PlatformFeedbackMsg> auto& m, Is<cybercue::platform_feedback_t> auto& o, auto f) {
  f(m.utime, o.utime), f(m.seq, o.seq), f(m.arrival_utime, o.arrival_utime), f(m.output, o.output);
  f(m.state, o.state), f(m.state_word, o.state_word), f(m.fault_word, o.fault_word), f(m.io_word, o.io_word);
  f(m.pose, o.pose), f(m.dof, o.dof), f(m.driver_state, o.driver_state), f(m.driver_fault, o.driver_fault);
}

template <typename L, typename M>
L Out(const M& m) {
  L o;
  Fields(m, o, kOut);
  return o;
}

}  // namespace

cybercue::stick_t ToLcm(const StickMsg& m) { return Out<cybercue::stick_t>(m); }
void FromLcm(const cybercue::stick_t& o, StickMsg& m) { Fields(m, o, kIn); }
cybercue::stick_info_t ToLcm(const StickInfoMsg& m) { return Out<cybercue::stick_info_t>(m); }
void FromLcm(const cybercue::stick_info_t& o, StickInfoMsg& m) { Fields(m, o, kIn); }
cybercue::tracking_state_t ToLcm(const StateMsg& m) { return Out<cybercue::tracking_state_t>(m); }
void FromLcm(const cybercue::tracking_state_t& o, StateMsg& m) { Fields(m, o, kIn); }
cybercue::actuator_setpoints_t ToLcm(const SetpointsMsg& m) { return Out<cybercue::actuator_setpoints_t>(m); }
void FromLcm(const cybercue::actuator_setpoints_t& o, SetpointsMsg& m) { Fields(m, o, kIn); }
cybercue::loop_timing_t ToLcm(const TimingMsg& m) { return Out<cybercue::loop_timing_t>(m); }
void FromLcm(const cybercue::loop_timing_t& o, TimingMsg& m) { Fields(m, o, kIn); }
cybercue::session_t ToLcm(const SessionMsg& m) {
  auto o = Out<cybercue::session_t>(m);
  if (o.text.size() > kSessionTextMax) o.text.resize(kSessionTextMax);
  return o;
}
void FromLcm(const cybercue::session_t& o, SessionMsg& m) { Fields(m, o, kIn); }
cybercue::aircraft_motion_t ToLcm(const AircraftMotionMsg& m) { return Out<cybercue::aircraft_motion_t>(m); }
void FromLcm(const cybercue::aircraft_motion_t& o, AircraftMotionMsg& m) { Fields(m, o, kIn); }
cybercue::simulator_motion_t ToLcm(const SimulatorMotionMsg& m) { return Out<cybercue::simulator_motion_t>(m); }
void FromLcm(const cybercue::simulator_motion_t& o, SimulatorMotionMsg& m) { Fields(m, o, kIn); }
cybercue::platform_feedback_t ToLcm(const PlatformFeedbackMsg& m) { return Out<cybercue::platform_feedback_t>(m); }
void FromLcm(const cybercue::platform_feedback_t& o, PlatformFeedbackMsg& m) { Fields(m, o, kIn); }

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
