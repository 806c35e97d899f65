#include "cybercue/display/cockpit_link.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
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
    f_.run_going = false;
  } else if (m.status & st::kRunning) {
    StartRun(arrival_ns);
  }
  flags_.Write(f_);
}

void CockpitLink::OnSession(const transport::SessionMsg& m, int64_t arrival_ns) noexcept {
  SessionView v;
  v.arrival_ns = arrival_ns;
  v.phase = m.phase;
  v.kind = m.kind;
  v.run = m.run;
  v.runs = m.runs;
  v.countdown_s = m.countdown_s;
  v.score = m.score;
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
  const int64_t last_state = s.has_state ? s.state.arrival_ns : INT64_MIN;
  if (f.run_going) {
    // Since the run began: the newest state, or the run's start if no state
    // came in this run yet.
    const int64_t ref = std::max(last_state, f.run_start_ns);
    if (now_ns - ref > kStaleNs) s.stale = true;
  }
  if (session_running) {
    const int64_t host = std::max({last_state, f.has_setpoints ? f.setpoints_arrival_ns : INT64_MIN,
                                   f.session_running_since_ns});
    if (now_ns - host > kStaleNs) s.stale = true;
  }
  return s;
}

void FillModel(const LinkSnapshot& s, DisplayModel& m, FaultNameFn fault_name) noexcept {
  m.has_state = s.has_state;
  m.e = s.has_state ? s.state.e_deg * std::numbers::pi / 180.0 : 0.0;
  m.running = s.running;
  m.stale = s.stale;
  m.fault = s.fault;
  if (s.fault) {
    char buf[kModelTextMax];
    const char* what = (s.status & transport::status::kFaulted) ? "platform parked, fault latched"
                       : (s.status & transport::status::kFault)   ? "safe park under way"
                                                                  : "the host reports a fault";
    if (s.fault_code != 0 && fault_name)
      std::snprintf(buf, sizeof buf, "fault %d (%s): %s", static_cast<int>(s.fault_code), fault_name(s.fault_code), what);
    else if (s.fault_code != 0)
      std::snprintf(buf, sizeof buf, "fault %d: %s", static_cast<int>(s.fault_code), what);
    else
      std::snprintf(buf, sizeof buf, "status 0x%x: %s", static_cast<unsigned>(s.status), what);
    SetText(m.fault_text, buf);
  } else {
    m.fault_text[0] = '\0';
  }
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
}

}  // namespace cybercue::display
