#include "cybercue/display/cockpit_link.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>

namespace cybercue::display {
namespace st = transport::status;

void CockpitLink::StartRun(int64_t arrival_ns) noexcept {
  if (!f_.run_going) {
    f_.run_going = true;
    f_.run_start_ns = arrival_ns;
  }
}

void CockpitLink::NoteSilence(int64_t arrival_ns) noexcept {
  if (!f_.run_going) return;
  const int64_t gap = arrival_ns - std::max(last_state_arrival_ns_, f_.run_start_ns);
  f_.state_gap_max_ns = std::max(f_.state_gap_max_ns, gap);
}

void CockpitLink::OnState(const transport::StateMsg& m, int64_t arrival_ns) noexcept {
  NoteSilence(arrival_ns);
  last_state_arrival_ns_ = arrival_ns;
  StateSample s;
  s.arrival_ns = arrival_ns;
  s.count = ++state_count_;
  s.seq = m.seq;
  s.utime = m.utime;
  s.t = m.t;
  s.e_deg = m.e;
  state_.Write(s);
  // The state of the tick that faulted (published after that tick's
  // setpoints) carries the fault bits: it does not start a new run.
  if (!(m.status & (st::kParking | st::kParked | kFaultBits))) StartRun(arrival_ns);
  flags_.Write(f_);
}

void CockpitLink::OnSetpoints(const transport::SetpointsMsg& m, int64_t arrival_ns) noexcept {
  f_.has_setpoints = true;
  f_.setpoints_arrival_ns = arrival_ns;
  f_.status = m.status;
  f_.fault_code = m.fault;
  // Parking, parked or a fault (the safe park): the run is over and no more
  // state will come, so silence is not "stale".
  if (m.status & (st::kParking | st::kParked | kFaultBits)) {
    NoteSilence(arrival_ns);
    f_.park_seen_ns = arrival_ns;
    f_.run_going = false;
  } else if (m.status & st::kRunning) {
    StartRun(arrival_ns);
  }
  flags_.Write(f_);
}

void CockpitLink::OnSession(const transport::SessionMsg& m, int64_t arrival_ns) noexcept {
  namespace ph = transport::session_phase;
  // A new session process: another session_id (drawn once per process; a
  // reordered datagram of the same process cannot fake it), or, from a
  // session that sends none, a seq that restarts; for the first message seen,
  // a young seq (a cockpit started mid-session clears nothing). What the
  // display knew of an earlier host's fault and of an earlier session's score
  // ends here.
  bool new_process;
  if (!have_session_seq_)
    new_process = m.seq < kNewSessionSeq;
  else if (m.session_id != 0 && last_session_id_ != 0)
    new_process = m.session_id != last_session_id_;
  else
    new_process = m.seq < last_session_seq_;
  have_session_seq_ = true;
  last_session_seq_ = m.seq;
  last_session_id_ = m.session_id;
  if (new_process) {
    ++f_.session_starts;
    score_ok_ = false;
    if (f_.has_setpoints && f_.setpoints_arrival_ns <= arrival_ns) {
      f_.status = 0;
      f_.fault_code = 0;
    }
  }
  // The score shown is that of the run that just ended with one: set by the
  // SCORE phase, kept through its break, the end and a pause, void from
  // anything else (an abort, the next countdown or run).
  if (m.phase == ph::kScore)
    score_ok_ = true;
  else if (m.phase != ph::kBreak && m.phase != ph::kDone && m.phase != ph::kPaused)
    score_ok_ = false;
  SessionView v;
  v.arrival_ns = arrival_ns;
  v.phase = m.phase;
  v.kind = m.kind;
  v.run = m.run;
  v.runs = m.runs;
  v.countdown_s = m.countdown_s;
  v.score = score_ok_ ? m.score : std::numeric_limits<double>::quiet_NaN();
  // Copies without allocating (the strings are the decoder's).
  const size_t nt = std::min(m.text.size(), kModelTextMax - 1);
  std::memcpy(v.text, m.text.data(), nt);
  const size_t nc = std::min(m.condition.size(), kModelTextMax - 1);
  std::memcpy(v.condition, m.condition.data(), nc);
  session_.Write(v);
  const bool running = m.phase == transport::session_phase::kRunning;
  if (running && !f_.session_running) f_.session_running_since_ns = arrival_ns;
  f_.session_running = running;
  if (!running) {  // the session says the run is over (or not begun)
    NoteSilence(arrival_ns);
    f_.run_going = false;
    f_.session_prerun_ns = arrival_ns;
  }
  flags_.Write(f_);
}

LinkSnapshot CockpitLink::Read(int64_t now_ns) const noexcept {
  LinkSnapshot s;
  Flags f;
  const bool have_flags = flags_.Read(f);
  s.has_state = state_.Read(s.state);
  s.has_session = session_.Read(s.session);
  if (!have_flags) return s;
  s.has_setpoints = f.has_setpoints;
  s.setpoints_arrival_ns = f.setpoints_arrival_ns;
  s.status = f.status;
  s.fault_code = f.fault_code;
  s.state_gap_max_ns = f.state_gap_max_ns;
  s.fault = f.has_setpoints && ((f.status & kFaultBits) != 0 || f.fault_code != 0);
  const bool session_fresh = s.has_session && now_ns - s.session.arrival_ns <= kSessionFreshNs;
  const bool session_running = f.session_running && session_fresh;
  s.running = f.run_going || session_running;
  s.tracking = f.run_going;
  s.state_in_run = s.has_state && f.run_going && s.state.arrival_ns >= f.run_start_ns;
  s.session_starts = f.session_starts;
  if (session_running) {
    // This run is over when the host parks (or faults) after the session's
    // pre-run phases: after tracking, or an abort during the engage ramp.
    s.run_over = !f.run_going && f.park_seen_ns > f.session_prerun_ns;
    s.engaging = !f.run_going && !s.run_over;
  } else {
    const bool sp_fresh = f.has_setpoints && now_ns - f.setpoints_arrival_ns <= kSessionFreshNs;
    s.engaging = !f.run_going && sp_fresh && (f.status & st::kEngaging) != 0;
  }
  const int64_t last_state = s.has_state ? s.state.arrival_ns : INT64_MIN;
  if (f.run_going) {
    // Since the run began: the newest state, or the run's start if no state
    // came in this run yet.
    const int64_t ref = std::max(last_state, f.run_start_ns);
    if (now_ns - ref > kStaleNs) s.stale = true;
  }
  if (session_running) {
    const int64_t host =
        std::max({last_state, f.has_setpoints ? f.setpoints_arrival_ns : INT64_MIN, f.session_running_since_ns});
    if (now_ns - host > kStaleNs) s.stale = true;
  }
  return s;
}

void FillModel(const LinkSnapshot& s, DisplayModel& m, FaultNameFn fault_name) noexcept {
  // The line shows only a state of the run being tracked.
  m.has_state = s.state_in_run;
  m.e = s.state_in_run ? s.state.e_deg * std::numbers::pi / 180.0 : 0.0;
  m.running = s.tracking;
  m.engaging = s.engaging;
  m.run_over = s.run_over;
  const bool live = s.state_in_run && s.tracking && !s.stale;
  m.state_seq = live ? s.state.seq : -1;
  m.state_t = live ? s.state.t : 0.0;
  m.stale = s.stale;
  m.fault = s.fault;
  if (s.fault) {
    char buf[kModelTextMax];
    const char* what = (s.status & transport::status::kFaulted) ? "platform parked, fault latched"
                       : (s.status & transport::status::kFault) ? "safe park under way"
                                                                : "the host reports a fault";
    if (s.fault_code != 0 && fault_name)
      std::snprintf(buf, sizeof buf, "fault %d (%s): %s", static_cast<int>(s.fault_code), fault_name(s.fault_code),
                    what);
    else if (s.fault_code != 0)
      std::snprintf(buf, sizeof buf, "fault %d: %s", static_cast<int>(s.fault_code), what);
    else
      std::snprintf(buf, sizeof buf, "status 0x%x: %s", static_cast<unsigned>(s.status), what);
    SetText(m.fault_text, buf);
  } else {
    m.fault_text[0] = '\0';
  }
  // Every session field from the newest message only: nothing of an earlier
  // message (a condition name a blind session no longer sends) is kept.
  m.has_session = s.has_session;
  if (s.has_session) {
    m.phase = s.session.phase;
    m.kind = s.session.kind;
    m.run = s.session.run;
    m.runs = s.session.runs;
    m.countdown_s = s.session.countdown_s;
    m.score = s.session.score;
    SetText(m.session_text, s.session.text);
    SetText(m.condition, s.session.condition);
  }
  if (!s.has_state && !s.has_setpoints && !s.has_session)
    SetText(m.status_text, "waiting for the host (no CYBERCUE_STATE yet)");
  else if (!s.running && !s.has_session && s.has_state)
    SetText(m.status_text, "run ended");
  else
    m.status_text[0] = '\0';
  // What the host says about the stick it receives, while a run goes (or is
  // expected): from the newest setpoints.
  if (s.running && (s.status & st::kStickInvalid))
    SetText(m.status_text, "host: the stick reports no device -- u fading to 0");
  else if (s.running && (s.status & st::kStickStale))
    SetText(m.status_text, "host: no valid stick -- u fading to 0");
  else if (s.running && (s.status & st::kStickForeign))
    SetText(m.status_text, "host: rejected samples of another stick publisher");
}

// ---- The console's lines. ----

void CockpitConsole::Add(const char* fmt, const char* arg) noexcept {
  if (n_ >= kMaxLines) return;
  std::snprintf(lines_[n_++], sizeof lines_[0], fmt, arg);
}

int CockpitConsole::Update(const LinkSnapshot& s, const DisplayModel& m) noexcept {
  namespace hs = transport::status;
  n_ = 0;
  if (s.session_starts != session_starts_)
    Add("a new session started%s", was_fault_ && !s.fault ? ": the earlier host fault is cleared" : "");
  session_starts_ = s.session_starts;
  if (s.tracking != was_tracking_) Add(s.tracking ? "run started (state arriving)" : "run ended");
  if (s.stale && !was_stale_) ++stale_episodes_;
  if (s.stale != was_stale_)
    Add(s.stale ? "WARNING: STATE STALE: no CYBERCUE_STATE for %s during a run" : "state no longer stale", "200 ms");
  if (s.fault != was_fault_) Add(s.fault ? "WARNING: HOST FAULT: %s" : "host fault cleared", m.fault_text);
  // The host's view of the stick. "No valid stick" from its stale or invalid
  // bits while a run goes; "valid again" only from a tracking tick that says
  // so (RUNNING without them): the park after a fault carries no stale bit
  // and says nothing about the stick.
  const bool bad = s.running && (s.status & (hs::kStickStale | hs::kStickInvalid)) != 0;
  const bool good = s.tracking && (s.status & hs::kRunning) != 0 && !bad;
  if (!s.running) {
    host_stick_bad_ = false;
  } else if (bad) {
    if (!host_stick_bad_) Add("WARNING: the host sees no valid stick (u fading to 0)");
    host_stick_bad_ = true;
  } else if (good) {
    if (host_stick_bad_) Add("the host has a valid stick again");
    host_stick_bad_ = false;
  }
  was_tracking_ = s.tracking;
  was_stale_ = s.stale;
  was_fault_ = s.fault;
  return n_;
}

}  // namespace cybercue::display
