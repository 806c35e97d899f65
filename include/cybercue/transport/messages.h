#pragma once
// Plain mirrors of the msg/*.lcm types, so code above transport never sees a
// middleware header. Units as in the .lcm files (degrees, us since the Unix
// epoch); status bits as in actuator_setpoints_t.lcm. The run record's
// converters to and from the state message (ToStateMsg, AppendToRecord) are
// here too. Each mirror's fields are copied once per middleware: to and from
// the LCM types in src/transport/lcm_codec.cpp, to and from the Fast DDS
// types in src/transport/dds_codec.cpp. == compares every field.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cybercue/task/run_record.h"
#include "cybercue/task/run_row.h"
#include "cybercue/units.h"

namespace cybercue::transport {

inline constexpr const char* kStickChannel = "CYBERCUE_STICK";
inline constexpr const char* kStateChannel = "CYBERCUE_STATE";
inline constexpr const char* kSetpointsChannel = "CYBERCUE_SETPOINTS";
inline constexpr const char* kTimingChannel = "CYBERCUE_TIMING";
inline constexpr const char* kSessionChannel = "CYBERCUE_SESSION";
inline constexpr const char* kStickInfoChannel = "CYBERCUE_STICK_INFO";
inline constexpr const char* kDdsStateTopic = "rt/cybercue/state";
inline constexpr const char* kDdsSetpointsTopic = "rt/cybercue/setpoints";

// actuator_setpoints_t.status bits (kept equal to the STATUS_* constants
// in msg/actuator_setpoints_t.lcm; a test checks).
namespace status {
inline constexpr int32_t kLimited = 1;
inline constexpr int32_t kStickStale = 2;
inline constexpr int32_t kEngaging = 4;
inline constexpr int32_t kParking = 8;
inline constexpr int32_t kRunning = 16;
inline constexpr int32_t kStickRejected = 32;
inline constexpr int32_t kOverrun = 64;
inline constexpr int32_t kParked = 128;
inline constexpr int32_t kNoPlatform = 256;
inline constexpr int32_t kFault = 512;          // a fault was detected: safe park under way
inline constexpr int32_t kFaulted = 1024;       // safe park done (or setpoint held): latched
inline constexpr int32_t kStickInvalid = 2048;  // the stick publisher reports no device
inline constexpr int32_t kStickForeign = 4096;  // samples of another publisher were rejected this tick
inline constexpr int32_t kMotionStale =
    8192;  // live motion (host --motion) stale or not yet received: fading to neutral
inline constexpr int32_t kMotionRejected = 16384;  // a live motion sample was rejected this tick
}  // namespace status

// stick_t.flags bits (msg/stick_t.lcm).
namespace stick_flags {
inline constexpr int32_t kInvalid = 1;
inline constexpr int32_t kSynthetic = 2;  // generated (cybercue stick), not read from a device
}  // namespace stick_flags

struct StickMsg {
  int64_t utime = 0, seq = 0;
  double u = 0;               // deg
  int64_t publisher_id = 0;   // random per publishing process; 0: unidentified
  int64_t session_nonce = 0;  // random per sample stream
  int32_t flags = 0;          // stick_flags::*
  bool operator==(const StickMsg&) const = default;
};
// stick_info_t (msg/stick_info_t.lcm): who publishes the stick, on
// CYBERCUE_STICK_INFO at 2 Hz and on every change.
namespace stick_source {
inline constexpr int32_t kUnknown = 0;
inline constexpr int32_t kDevice = 1;     // a cockpit reading a joystick through its profile
inline constexpr int32_t kSynthetic = 2;  // cybercue stick (sine or file)
}  // namespace stick_source
namespace stick_info_flags {
inline constexpr int32_t kConnected = 1;  // the device is attached now
}  // namespace stick_info_flags
struct StickInfoMsg {
  int64_t utime = 0;
  int64_t publisher_id = 0, session_nonce = 0;  // as in the StickMsg samples described
  int32_t source = stick_source::kUnknown;
  int32_t flags = 0;         // stick_info_flags::*
  std::string publisher;     // "cybercue cockpit 0.1.0"
  std::string device_name;   // SDL's name, or what generates synthetic samples
  std::string device_guid;   // 32 hex digits; "" when synthetic
  std::string profile_file;  // as given to the publisher; "" none
  std::string profile_hash;  // "fnv1a64:<16 hex>" of the profile's bytes; "" none
  bool operator==(const StickInfoMsg&) const = default;
};

struct StateMsg {
  int64_t utime = 0, seq = 0;
  double t = 0, ft = 0, fd = 0, phi = 0, e = 0, phi_w = 0, u = 0;  // s, deg
  int32_t status = 0, fault = 0;                                   // as in SetpointsMsg
  bool operator==(const StateMsg&) const = default;
};

// The state message of one logged tick: seq = k, t, and the row's angles and
// u (rad) in the message's degrees. Runs in the host's writer thread: no
// allocation, no locks.
inline StateMsg ToStateMsg(const task::RunRow& w, int64_t utime, int32_t status, int32_t fault) noexcept {
  StateMsg m;
  m.utime = utime;
  m.seq = w.k;
  m.t = w.t;
  m.ft = w.ft * kRadToDeg;
  m.fd = w.fd * kRadToDeg;
  m.phi = w.phi * kRadToDeg;
  m.e = w.e * kRadToDeg;
  m.phi_w = w.phi_w * kRadToDeg;
  m.u = w.u * kRadToDeg;
  m.status = status;
  m.fault = fault;
  return m;
}

// Appends a state message's columns (degrees -> rad) to a run record: how a
// host log is read back (host_log.h). Allocates.
inline void AppendToRecord(const StateMsg& m, task::RunRecord& r) {
  r.t.push_back(m.t);
  r.ft.push_back(m.ft * kDegToRad);
  r.fd.push_back(m.fd * kDegToRad);
  r.phi.push_back(m.phi * kDegToRad);
  r.e.push_back(m.e * kDegToRad);
  r.phi_w.push_back(m.phi_w * kDegToRad);
  r.u.push_back(m.u * kDegToRad);
}
struct SetpointsMsg {
  int64_t utime = 0, seq = 0;
  double pose[6] = {0, 0, 0, 0, 0, 0};    // m, deg
  double length[6] = {0, 0, 0, 0, 0, 0};  // m
  int32_t status = 0;
  int32_t fault = 0;  // host::FaultCode, 0 = none
  bool operator==(const SetpointsMsg&) const = default;
};
struct TimingMsg {
  int64_t utime = 0, ticks = 0, overruns = 0;
  double wake_latency_p50_us = 0, wake_latency_p99_us = 0, wake_latency_max_us = 0;
  double step_time_p99_us = 0;
  bool operator==(const TimingMsg&) const = default;
};

// session_t (msg/session_t.lcm): the experiment session's view for the
// pilot station.
namespace session_phase {
inline constexpr int32_t kIdle = 0;
inline constexpr int32_t kWaiting = 1;
inline constexpr int32_t kCountdown = 2;
inline constexpr int32_t kRunning = 3;
inline constexpr int32_t kScore = 4;
inline constexpr int32_t kBreak = 5;
inline constexpr int32_t kPaused = 6;
inline constexpr int32_t kAborted = 7;
inline constexpr int32_t kDone = 8;
}  // namespace session_phase
namespace session_kind {
inline constexpr int32_t kNone = 0;
inline constexpr int32_t kTraining = 1;
inline constexpr int32_t kMeasurement = 2;
}  // namespace session_kind
namespace session_flags {
inline constexpr int32_t kBlind = 1;  // condition names withheld from the pilot station
}  // namespace session_flags
inline constexpr size_t kSessionTextMax = 120;  // bytes of SessionMsg::text kept on the wire

struct SessionMsg {
  int64_t utime = 0, seq = 0;
  int32_t phase = session_phase::kIdle;
  std::string subject, condition;
  int32_t kind = session_kind::kNone;
  int32_t run = 0, runs = 0;
  double countdown_s = 0;
  double score = 0;  // deg RMS e; NaN: none yet
  std::string text;
  // Random, nonzero, drawn once per session process (and so per host): a
  // station that sees a new one drops what it latched from the old (a fault).
  int64_t session_id = 0;
  int32_t flags = 0;  // session_flags::*
  bool operator==(const SessionMsg&) const = default;
};

}  // namespace cybercue::transport
