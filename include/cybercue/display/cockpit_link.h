#pragma once
// What the cockpit knows about the host and the session, kept by the LCM
// receiver thread and read by the render loop once per frame (lock-free,
// newest value only: there is no queue of old states).
//
// A run is GOING from the first CYBERCUE_STATE (or setpoints with the RUNNING
// bit) until the host reports the run's end (setpoints with PARKING, PARKED,
// FAULT or FAULTED) or the session reports a phase other than RUNNING. The state is
// STALE when a run is going and no CYBERCUE_STATE arrived for more than
// kStaleNs (200 ms) -- a host that dies or a network that drops mid-run --
// or when a fresh session message says RUNNING and neither state nor
// setpoints arrived for kStaleNs. A run that ends normally is not stale.
// A FAULT is shown while the newest setpoints carry STATUS_FAULT (safe park
// under way) or STATUS_FAULTED (latched), or a nonzero fault code, until
// setpoints without them arrive or a NEW SESSION PROCESS starts (its session_t
// carries another session_id than the last one; for a session that sends no
// id, its seq restarts below the previous one; for the first session message
// seen, its seq < kNewSessionSeq): a fault that arrived before that belongs
// to an earlier host process.
//
// TRACKING is the host stepping the run (the run going, as above); the
// session's RUNNING phase also covers the engage ramp before it (ENGAGING:
// "GET READY" holds) and the park after it (RUN_OVER). The SCORE is kept
// only for a run that ended with one: it is NaN from an abort (or a new
// countdown, run or session) until the session's next SCORE phase.
//
// The link also keeps the longest SILENCE seen during a run: the longest
// time, by the receiver's arrival stamps, from the newest state (or the run's
// start) to the next state or to the message that ends the run. A STALE
// warning implies a silence over kStaleNs; the cockpit writes it to its
// timing file so a stale episode can be told from a machine that stalled.
//
// On* are called by one receiver thread; Read by any thread. No allocation,
// no locks.
#include <cstdint>

#include "cybercue/display/compensatory_display.h"
#include "cybercue/display/latest_value.h"
#include "cybercue/transport/messages.h"

namespace cybercue::display {

// The setpoints status bits that mean "the host reports a fault".
inline constexpr int32_t kFaultBits = transport::status::kFault | transport::status::kFaulted;
inline constexpr int64_t kStaleNs = 200'000'000;
// A session message older than this no longer makes the cockpit expect state.
inline constexpr int64_t kSessionFreshNs = 1'000'000'000;
// The first session message seen starts a new session process only when its
// seq is below this (the session publishes at 10 Hz: its first ~5 s).
inline constexpr int64_t kNewSessionSeq = 50;

struct StateSample {
  int64_t arrival_ns = 0;  // CLOCK_MONOTONIC at the receiver
  int64_t count = 0;       // state messages received so far
  int64_t seq = 0, utime = 0;
  double t = 0, e_deg = 0;  // s, deg (as on the wire)
};

struct SessionView {
  int64_t arrival_ns = 0;
  int32_t phase = transport::session_phase::kIdle;
  int32_t kind = transport::session_kind::kNone;
  int32_t run = 0, runs = 0;
  double countdown_s = 0, score = 0;
  char text[kModelTextMax] = {};
  char condition[kModelTextMax] = {};
};

struct LinkSnapshot {
  bool has_state = false;
  StateSample state;
  bool has_setpoints = false;
  int64_t setpoints_arrival_ns = 0;
  int32_t status = 0;         // newest setpoints status bits
  int32_t fault_code = 0;     // newest setpoints fault code (host::FaultCode; 0 none)
  bool running = false;       // a run is going, or the session says RUNNING (fresh)
  bool tracking = false;      // the host steps the run (the RUN cue)
  bool state_in_run = false;  // the newest state belongs to the run being tracked
  bool engaging = false;      // a run is about to start: the session's RUNNING before tracking, or ENGAGING setpoints
  bool run_over = false;      // the session's RUNNING, and the host parks (after tracking, or an abort in the engage)
  bool stale = false, fault = false;
  int64_t session_starts = 0;    // new session processes seen (each clears an earlier fault)
  int64_t state_gap_max_ns = 0;  // the longest silence during a run so far (see above)
  bool has_session = false;
  SessionView session;
};

class CockpitLink {
 public:
  void OnState(const transport::StateMsg& m, int64_t arrival_ns) noexcept;
  void OnSetpoints(const transport::SetpointsMsg& m, int64_t arrival_ns) noexcept;
  void OnSession(const transport::SessionMsg& m, int64_t arrival_ns) noexcept;
  LinkSnapshot Read(int64_t now_ns) const noexcept;

 private:
  struct Flags {
    bool run_going = false;
    int64_t run_start_ns = 0;
    bool has_setpoints = false;
    int64_t setpoints_arrival_ns = 0;
    int32_t status = 0;
    int32_t fault_code = 0;
    bool session_running = false;
    int64_t session_running_since_ns = 0;
    int64_t state_gap_max_ns = 0;
    int64_t park_seen_ns = INT64_MIN;       // the newest setpoints with park or fault bits
    int64_t session_prerun_ns = INT64_MIN;  // the newest session message not RUNNING
    int64_t session_starts = 0;
  };
  void StartRun(int64_t arrival_ns) noexcept;
  // A state, or the end of the run, arrives: the silence before it counts.
  void NoteSilence(int64_t arrival_ns) noexcept;
  int64_t last_state_arrival_ns_ = INT64_MIN;
  Flags f_;  // the receiver's own copy
  int64_t state_count_ = 0;
  bool have_session_seq_ = false;
  int64_t last_session_seq_ = 0;
  int64_t last_session_id_ = 0;  // 0: none seen, or a session that sends none
  bool score_ok_ = false;        // the session's score belongs to the run that just ended
  LatestValue<StateSample> state_;
  LatestValue<Flags> flags_;
  LatestValue<SessionView> session_;
};

// Fills the model's state, run, stale, fault and session fields from a
// snapshot (e converted to rad). Leaves the stick fields alone. `fault_name`,
// when given, names a fault code for the warning's text (the cockpit passes
// host::FaultName; this library does not depend on the host's).
using FaultNameFn = const char* (*)(int32_t code);
// Also sets the status line to the host's stick bits while a run goes.
void FillModel(const LinkSnapshot& s, DisplayModel& m, FaultNameFn fault_name = nullptr) noexcept;

// What the cockpit says on its console, once per change: the run's start and
// end (the host's tracking), stale state, host faults, the host's view of the
// stick, a new session. Update once per frame with that frame's snapshot and
// model (after FillModel); line(i) for i < the count it returns. No
// allocation.
class CockpitConsole {
 public:
  static constexpr int kMaxLines = 8;
  int Update(const LinkSnapshot& s, const DisplayModel& m) noexcept;
  const char* line(int i) const noexcept { return lines_[i]; }
  int64_t stale_episodes() const noexcept { return stale_episodes_; }

 private:
  void Add(const char* fmt, const char* arg = "") noexcept;
  char lines_[kMaxLines][2 * kModelTextMax] = {};
  int n_ = 0;
  bool was_tracking_ = false, was_stale_ = false, was_fault_ = false, host_stick_bad_ = false;
  int64_t session_starts_ = 0, stale_episodes_ = 0;
};

}  // namespace cybercue::display
