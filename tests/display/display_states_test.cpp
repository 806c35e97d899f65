// What the pilot sees at each state of a session, from the messages a real
// session and host publish, laid out on synthetic arrival times and fed
// through the cockpit's own chain (CockpitLink -> FillModel -> DrawFrame) into
// a window of SDL's offscreen video driver, read back with
// SDL_RenderReadPixels. Checked on the pixels (the RUN cue's green, the line's
// colour and its angle by a principal-axis fit, the warning box) and on the
// frame's composed text:
//   - countdown and the engage ramp: no RUN cue, "GET READY" held, the line
//     neutral (not frozen at the previous run's e);
//   - the run: RUN cue, the line at the state's e;
//   - the park: RUN off, the line neutral, "END OF RUN";
//   - the score: shown once, with one rounding;
//   - an abort: no score in its break (the session still sends the previous
//     run's);
//   - a new session process clears an earlier host's fault, and only that;
//   - blind: no condition name that the newest message did not carry.
// With CYBERCUE_DISPLAY_SHOTS=DIR the frames are also saved there as BMPs.
#include <gtest/gtest.h>

#include <SDL.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "cybercue/display/cockpit_link.h"
#include "cybercue/display/compensatory_display.h"
#include "cybercue/display/window.h"

namespace cybercue::display {
namespace {

namespace st = transport::status;
namespace ph = transport::session_phase;
constexpr int64_t kMs = 1'000'000;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kAngleTolDeg = 0.5;  // as the line-angle sweep
constexpr int kW = 800, kH = 600;
// The engage ramp of the shipped platform: about 2.1 s of ENGAGING setpoints
// between the session's RUNNING and the first tracking tick.
constexpr int64_t kEngageMs = 2100;

struct Shot {
  std::vector<uint32_t> px;  // 0xRRGGBB
  FrameText text;
  size_t Count(Rgb c) const {
    const uint32_t want = (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b;
    size_t n = 0;
    for (uint32_t p : px) n += p == want;
    return n;
  }
  // The principal axis (deg, clockwise positive on screen) of one colour.
  double AngleDeg(Rgb c) const {
    const uint32_t want = (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b;
    double n = 0, mx = 0, my = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (px[y * kW + x] == want) n += 1, mx += x, my += y;
    mx /= n;
    my /= n;
    double sxx = 0, syy = 0, sxy = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (px[y * kW + x] == want) sxx += (x - mx) * (x - mx), syy += (y - my) * (y - my), sxy += (x - mx) * (y - my);
    return 0.5 * std::atan2(2 * sxy, sxx - syy) / kDeg;
  }
  bool HasText(TextRole r) const { return text.Find(r) != nullptr; }
  std::string Text(TextRole r) const { return text.Find(r) ? text.Find(r)->text : ""; }
  // Any composed text containing `what`.
  bool AnyTextHas(const char* what) const {
    for (int i = 0; i < text.n; ++i)
      if (std::strstr(text.item[i].text, what)) return true;
    return false;
  }
};

// The offscreen driver's window, as the cockpit opens it (software renderer,
// so every run draws the same pixels).
class Screen {
 public:
  Screen() {
    setenv("SDL_VIDEODRIVER", "offscreen", 1);
    WindowOptions o;
    o.width = kW;
    o.height = kH;
    o.software = true;
    win_ = std::make_unique<Window>(o);
  }
  Shot Draw(const DisplayModel& m, const char* name) {
    Shot s;
    int w = 0, h = 0;
    win_->OutputSize(w, h);
    EXPECT_EQ(w, kW);
    EXPECT_EQ(h, kH);
    DrawFrame(win_->renderer(), m, kW, kH);
    ComposeText(m, kW, kH, s.text);
    s.px.resize(static_cast<size_t>(kW) * kH);
    EXPECT_EQ(SDL_RenderReadPixels(win_->renderer(), nullptr, SDL_PIXELFORMAT_ARGB8888, s.px.data(), 4 * kW), 0)
        << SDL_GetError();
    for (auto& p : s.px) p &= 0xffffff;
    if (const char* dir = std::getenv("CYBERCUE_DISPLAY_SHOTS"))
      SaveRendererBmp(win_->renderer(), kW, kH, std::string(dir) + "/" + name + ".bmp");
    SDL_RenderPresent(win_->renderer());
    return s;
  }

 private:
  std::unique_ptr<Window> win_;
};

Screen& TheScreen() {
  static Screen s;
  return s;
}

// A session process and its host as the cockpit hears them.
class Feed {
 public:
  explicit Feed(int64_t first_seq = 0) : seq_(first_seq) {}
  CockpitLink link;
  DisplayModel model;
  int64_t now = 1000 * kMs;

  transport::SessionMsg Msg(int32_t phase, const char* text, double countdown = 0) {
    transport::SessionMsg m;
    m.seq = seq_++;
    m.phase = phase;
    m.subject = "S1";
    m.condition = condition;
    m.kind = transport::session_kind::kTraining;
    m.run = run;
    m.runs = 6;
    m.countdown_s = countdown;
    m.score = score;
    m.text = text;
    return m;
  }
  void Session(int32_t phase, const char* text, double countdown = 0) {
    link.OnSession(Msg(phase, text, countdown), now);
  }
  void Setpoints(int32_t status, int32_t fault = 0) {
    transport::SetpointsMsg m;
    m.status = status;
    m.fault = fault;
    link.OnSetpoints(m, now);
  }
  void State(double e_deg, int64_t k) {
    transport::StateMsg m;
    m.seq = k;
    m.t = 0.01 * k;
    m.e = e_deg;
    m.status = st::kRunning;
    link.OnState(m, now);
  }
  // ms of host ticks at 100 Hz with `status`, the session repeating `phase` at 10 Hz.
  void Ticks(int64_t ms, int32_t status, int32_t phase, const char* text) {
    for (int64_t t = 0; t < ms; t += 10) {
      now += 10 * kMs;
      Setpoints(status);
      if (t % 100 == 0) Session(phase, text);
    }
  }
  // A tracking run: `ms` of states whose e ends at e_end_deg.
  void Track(int64_t ms, double e_end_deg) {
    for (int64_t k = 0; k * 10 < ms; ++k) {
      now += 10 * kMs;
      Setpoints(st::kRunning);
      State(e_end_deg * (k + 1) * 10 / ms, k);
      if (with_session && k % 10 == 0) Session(ph::kRunning, "training run 2 of 6");
    }
  }
  Shot Look(const char* name) {
    FillModel(link.Read(now), model);
    SetText(model.stick_text, "display only (--no-stick)");
    return TheScreen().Draw(model, name);
  }

  bool with_session = true;
  std::string condition = "k0.5-w0.5";
  int32_t run = 1;
  double score = NAN;

 private:
  int64_t seq_;
};

void ExpectNeutralLine(const Shot& s, const char* where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(s.Count(colour::kTargetLine), 0u) << "a live (white) line";
  ASSERT_GT(s.Count(colour::kTargetLineIdle), 500u) << "no neutral line";
  EXPECT_NEAR(s.AngleDeg(colour::kTargetLineIdle), 0.0, kAngleTolDeg) << "the neutral line is level";
}

// Run 1 of a session, its score and break, then run 2's countdown, engage,
// run and park: RUN lights with the host's tracking, and the line is live only
// then.
TEST(DisplayStates, RunCueAndLineFollowTheHostsTracking) {
  Feed f;
  f.Session(ph::kWaiting, "training run 1 of 6");
  f.Session(ph::kRunning, "training run 1 of 6");
  f.Ticks(kEngageMs, st::kEngaging, ph::kRunning, "training run 1 of 6");
  f.Track(1000, 8.0);  // run 1 ends at e = 8 deg
  f.Ticks(2000, st::kParking, ph::kRunning, "training run 1 of 6");
  f.now += 10 * kMs;
  f.Setpoints(st::kParked);
  f.score = 1.2;
  f.Session(ph::kScore, "score 1.200 deg");
  f.Session(ph::kBreak, "break", 10);
  f.now += 100 * kMs;
  ExpectNeutralLine(f.Look("break"), "the break after run 1");
  EXPECT_EQ(f.Look("break").Count(colour::kRunCue), 0u);

  f.run = 2;
  f.Session(ph::kWaiting, "training run 2 of 6");
  f.now += 500 * kMs;
  const Shot waiting = f.Look("waiting");
  ExpectNeutralLine(waiting, "waiting for the operator");
  f.Session(ph::kCountdown, "training run 2 of 6", 2.4);
  f.now += 50 * kMs;
  const Shot cd = f.Look("countdown");
  ExpectNeutralLine(cd, "countdown");
  EXPECT_EQ(cd.Count(colour::kRunCue), 0u);
  EXPECT_EQ(cd.Text(TextRole::kCountdown), "3");
  EXPECT_EQ(cd.Text(TextRole::kGetReady), "GET READY");

  // The countdown reaches 0: the session says RUNNING, the host engages.
  f.Session(ph::kRunning, "training run 2 of 6");
  int64_t at = 0;
  for (int64_t next : {int64_t{50}, int64_t{1000}, kEngageMs - 50}) {
    f.Ticks(next - at, st::kEngaging, ph::kRunning, "training run 2 of 6");
    at = next;
    const Shot e = f.Look(at == 1000 ? "engage" : "engage-edge");
    SCOPED_TRACE("engage ramp at " + std::to_string(at) + " ms");
    EXPECT_EQ(e.Count(colour::kRunCue), 0u) << "RUN before the host tracks";
    EXPECT_FALSE(e.HasText(TextRole::kRunCue));
    EXPECT_EQ(e.Text(TextRole::kGetReady), "GET READY") << "GET READY must hold through the engage ramp";
    ExpectNeutralLine(e, "engage ramp");
    EXPECT_EQ(e.Count(colour::kWarningBox), 0u);
  }
  f.Ticks(kEngageMs - at, st::kEngaging, ph::kRunning, "training run 2 of 6");

  // Tracking: RUN, and the line at the state's e.
  f.Track(500, 5.0);
  const Shot run = f.Look("run");
  EXPECT_GT(run.Count(colour::kRunCue), 50u);
  EXPECT_EQ(run.Text(TextRole::kRunCue), "RUN");
  EXPECT_FALSE(run.HasText(TextRole::kGetReady));
  ASSERT_GT(run.Count(colour::kTargetLine), 500u);
  EXPECT_NEAR(run.AngleDeg(colour::kTargetLine), 5.0, kAngleTolDeg);
  EXPECT_EQ(f.model.state_seq, 49);

  // The host parks: RUN off, the line neutral, while the session still says RUNNING.
  f.Ticks(500, st::kParking, ph::kRunning, "training run 2 of 6");
  const Shot park = f.Look("park");
  EXPECT_EQ(park.Count(colour::kRunCue), 0u) << "RUN while the host parks";
  ExpectNeutralLine(park, "parking");
  EXPECT_EQ(park.Text(TextRole::kPhase), "END OF RUN");
  EXPECT_FALSE(park.HasText(TextRole::kGetReady));
}

// The operator aborts during the engage ramp: the host parks before it ever
// tracked. GET READY stops with the park; END OF RUN, no RUN cue.
TEST(DisplayStates, AbortDuringTheEngageRamp) {
  Feed f;
  f.Session(ph::kCountdown, "training run 1 of 6", 1);
  f.Session(ph::kRunning, "training run 1 of 6");
  f.Ticks(1000, st::kEngaging, ph::kRunning, "training run 1 of 6");
  EXPECT_EQ(f.Look("engage-abort-before").Text(TextRole::kGetReady), "GET READY");
  f.Ticks(300, st::kParking, ph::kRunning, "training run 1 of 6");
  const Shot s = f.Look("engage-abort");
  EXPECT_FALSE(s.HasText(TextRole::kGetReady)) << "GET READY while the platform parks";
  EXPECT_EQ(s.Text(TextRole::kPhase), "END OF RUN");
  EXPECT_EQ(s.Count(colour::kRunCue), 0u);
  ExpectNeutralLine(s, "parking after an abort in the engage ramp");
}

// A host without a session (cybercue host with a platform): GET READY while
// it engages, RUN once it tracks.
TEST(DisplayStates, HostAloneEngageThenRun) {
  Feed f;
  f.with_session = false;
  f.Track(300, -4.0);
  f.Setpoints(st::kParked);
  f.now += 3000 * kMs;
  // The next host: engaging.
  for (int k = 0; k < 100; ++k) {
    f.now += 10 * kMs;
    f.Setpoints(st::kEngaging);
  }
  const Shot e = f.Look("host-engage");
  EXPECT_EQ(e.Count(colour::kRunCue), 0u);
  EXPECT_EQ(e.Text(TextRole::kGetReady), "GET READY");
  ExpectNeutralLine(e, "engaging, no session");
}

// The score: once on the screen, one rounding (the session's text repeats
// it in its own).
TEST(DisplayStates, ScoreShownOnceWithOneRounding) {
  for (double score : {1.435, 1.4349999, 0.005, 12.3456}) {
    Feed f;
    f.run = 3;
    f.score = score;
    char session_text[64];
    std::snprintf(session_text, sizeof session_text, "score %.3f deg", score);  // as cybercue session words it
    f.Session(ph::kScore, session_text);
    const Shot s = f.Look("score");
    SCOPED_TRACE(session_text);
    char want[2 * kModelTextMax];
    FormatScore(score, want);
    EXPECT_EQ(s.Text(TextRole::kScore), want);
    // The number appears in no other text.
    char digits[32];
    std::snprintf(digits, sizeof digits, "%.1f", std::trunc(score * 10) / 10);
    int with_number = 0;
    for (int i = 0; i < s.text.n; ++i) with_number += std::strstr(s.text.item[i].text, digits) != nullptr;
    EXPECT_EQ(with_number, 1) << "the score appears " << with_number << " times";
    EXPECT_EQ(s.Text(TextRole::kSessionLine), "training run 3 of 6");
    EXPECT_GT(s.Count(colour::kCountdown), 300u);  // the score's big digits
  }
}

// An aborted run: its "RUN ABORTED" and its break show no score, though the
// session's messages still carry the previous run's. The next completed
// run's score shows again.
TEST(DisplayStates, NoScoreAfterAnAbort) {
  Feed f;
  f.score = 1.2;
  f.Session(ph::kScore, "score 1.200 deg");
  f.Session(ph::kBreak, "break", 10);
  EXPECT_EQ(f.Look("break-with-score").Text(TextRole::kScore), "SCORE 1.20 DEG");
  const size_t score_px = f.Look("break-with-score").Count(colour::kCountdown);
  ASSERT_GT(score_px, 300u);

  f.run = 2;
  f.Session(ph::kWaiting, "training run 2 of 6");
  f.Session(ph::kCountdown, "training run 2 of 6", 1);
  f.Session(ph::kRunning, "training run 2 of 6");
  f.Ticks(kEngageMs, st::kEngaging, ph::kRunning, "training run 2 of 6");
  f.Track(1500, 3.0);
  f.Ticks(1000, st::kParking, ph::kRunning, "training run 2 of 6");  // the operator's 'a': the host parks
  f.Setpoints(st::kParked);
  f.Session(ph::kAborted, "run aborted");  // score still 1.2 on the wire
  const Shot ab = f.Look("abort");
  EXPECT_EQ(ab.Text(TextRole::kPhase), "RUN ABORTED");
  EXPECT_FALSE(ab.HasText(TextRole::kScore));
  EXPECT_FALSE(ab.AnyTextHas("1.2"));
  ExpectNeutralLine(ab, "aborted");
  f.now += 3000 * kMs;
  f.Session(ph::kBreak, "break", 10);
  const Shot br = f.Look("break-after-abort");
  EXPECT_FALSE(br.HasText(TextRole::kScore)) << "the previous run's score in the break after an abort";
  EXPECT_FALSE(br.AnyTextHas("SCORE"));
  EXPECT_EQ(br.Count(colour::kCountdown), 0u) << "score pixels in the break after an abort";
  EXPECT_EQ(br.Text(TextRole::kPhaseDetail), "BREAK 10 S");

  // Run 2 flown again and completed: its score shows.
  f.Session(ph::kCountdown, "training run 2 of 6", 1);
  f.Session(ph::kRunning, "training run 2 of 6");
  f.Track(500, 1.0);
  f.Setpoints(st::kParked);
  f.score = 0.9;
  f.Session(ph::kScore, "score 0.900 deg");
  EXPECT_EQ(f.Look("score-again").Text(TextRole::kScore), "SCORE 0.90 DEG");
  f.Session(ph::kBreak, "break", 10);
  EXPECT_EQ(f.Look("break-again").Text(TextRole::kScore), "SCORE 0.90 DEG");
}

// The host faulted (stick_lost, latched) and the session process ended. A
// new session process starts (its seq restarts): the old fault is no longer
// shown. A fault of the new session's own host is.
TEST(DisplayStates, NewSessionClearsAnEarlierHostsFault) {
  Feed a(/*first_seq=*/0);
  a.Session(ph::kWaiting, "training run 1 of 6");
  for (int k = 0; k < 300; ++k) a.Session(ph::kWaiting, "training run 1 of 6");  // minutes of waiting
  a.Session(ph::kRunning, "training run 1 of 6");
  a.Track(500, 2.0);
  a.Setpoints(st::kFault | st::kNoPlatform, 6);
  a.now += 10 * kMs;
  a.Setpoints(st::kFault | st::kFaulted | st::kParked | st::kNoPlatform, 6);
  a.Session(ph::kAborted, "run aborted: fault");
  const Shot faulted = a.Look("fault");
  EXPECT_GT(faulted.Count(colour::kWarningBox), 10000u);
  EXPECT_EQ(faulted.Text(TextRole::kWarningTitle), "HOST FAULT");

  // The session is restarted: a new process, seq from 0.
  a.now += 20'000 * kMs;
  transport::SessionMsg fresh = a.Msg(ph::kWaiting, "training run 1 of 6");
  fresh.seq = 0;
  a.link.OnSession(fresh, a.now);
  const Shot after = a.Look("new-session");
  EXPECT_EQ(after.Count(colour::kWarningBox), 0u) << "the earlier host's fault after a new session started";
  EXPECT_FALSE(after.HasText(TextRole::kWarningTitle));
  EXPECT_EQ(after.Text(TextRole::kPhase), "WAITING FOR THE OPERATOR");

  // The new session's own host faults: shown.
  fresh.seq = 1;
  fresh.phase = ph::kRunning;
  a.link.OnSession(fresh, a.now += 10 * kMs);
  a.Setpoints(st::kFault | st::kFaulted | st::kParked | st::kNoPlatform, 6);
  a.now += 10 * kMs;
  fresh.seq = 2;
  fresh.phase = ph::kAborted;
  a.link.OnSession(fresh, a.now);
  EXPECT_GT(a.Look("fault-again").Count(colour::kWarningBox), 10000u);

  // A cockpit started mid-session (first message seen with a high seq) does
  // not take it for a new session: a fault it saw just before stays.
  Feed late;
  late.Setpoints(st::kFault | st::kFaulted | st::kParked | st::kNoPlatform, 6);
  late.now += 10 * kMs;
  transport::SessionMsg mid = late.Msg(ph::kAborted, "run aborted: fault");
  mid.seq = 4000;
  late.link.OnSession(mid, late.now);
  EXPECT_GT(late.Look("late-cockpit").Count(colour::kWarningBox), 10000u);
}

// With session ids (every session_t of a session process carries the same
// random id), the id decides: a reordered datagram of the same session (a
// lower seq) keeps the fault; another id, whatever its seq, clears it.
TEST(DisplayStates, SessionIdDecidesANewSession) {
  Feed a(/*first_seq=*/0);
  transport::SessionMsg m = a.Msg(ph::kRunning, "training run 1 of 6");
  m.session_id = 0x5eed0001;
  m.seq = 10;
  a.link.OnSession(m, a.now);
  a.Track(100, 1.0);
  a.Setpoints(st::kFault | st::kFaulted | st::kParked | st::kNoPlatform, 6);
  a.now += 10 * kMs;
  m.phase = ph::kAborted;
  m.seq = 12;
  a.link.OnSession(m, a.now);
  m.seq = 11;  // an older datagram of the same session, delivered late
  a.link.OnSession(m, a.now += 10 * kMs);
  EXPECT_GT(a.Look("reordered").Count(colour::kWarningBox), 10000u)
      << "a reordered datagram of the same session cleared its own host's fault";

  m.session_id = 0x5eed0002;  // a new session process, first seen at a high seq
  m.seq = 4000;
  m.phase = ph::kWaiting;
  a.link.OnSession(m, a.now += 10 * kMs);
  EXPECT_EQ(a.Look("new-id").Count(colour::kWarningBox), 0u)
      << "a session with another id still shows the earlier host's fault";
}

// Blind: the session sends no condition name. The frame shows none, whatever
// earlier messages carried: it is, pixel for pixel, the frame of a cockpit
// that only ever heard the blind message.
TEST(DisplayStates, BlindShowsNoConditionName) {
  Feed seen;
  seen.Session(ph::kWaiting, "training run 1 of 6");
  const Shot named = seen.Look("named");
  EXPECT_EQ(named.Text(TextRole::kCondition), "condition k0.5-w0.5");  // not blind: shown outside a run
  seen.condition = "";
  seen.Session(ph::kWaiting, "training run 1 of 6");
  const Shot blind = seen.Look("blind");
  EXPECT_FALSE(blind.HasText(TextRole::kCondition));
  EXPECT_FALSE(blind.AnyTextHas("k0.5"));
  EXPECT_FALSE(blind.AnyTextHas("condition"));

  Feed only;
  only.condition = "";
  only.Session(ph::kWaiting, "training run 1 of 6");
  const Shot fresh = only.Look("blind-fresh");
  size_t differ = 0;
  for (size_t i = 0; i < fresh.px.size(); ++i) differ += fresh.px[i] != blind.px[i];
  EXPECT_EQ(differ, 0u);
  // And the named frame differs from it (the check can see a name).
  size_t named_differ = 0;
  for (size_t i = 0; i < fresh.px.size(); ++i) named_differ += fresh.px[i] != named.px[i];
  EXPECT_GT(named_differ, 100u);
  // Through every phase of a blind run: no condition name anywhere.
  for (int32_t phase : {ph::kCountdown, ph::kRunning, ph::kScore, ph::kBreak, ph::kAborted, ph::kPaused, ph::kDone}) {
    only.Session(phase, "training run 1 of 6", 3);
    const Shot s = only.Look("blind-phase");
    EXPECT_FALSE(s.HasText(TextRole::kCondition)) << phase;
    EXPECT_FALSE(s.AnyTextHas("k0.5")) << phase;
  }
}

// The console: "the host has a valid stick again" only when a tracking tick
// says so, never from a safe park (which carries no stale bit) while the
// stick is still dead.
TEST(CockpitConsoleLines, ValidStickAgainOnlyFromATrackingTick) {
  auto said = [](CockpitConsole& c, Feed& f, const char* what) {
    FillModel(f.link.Read(f.now), f.model);
    const int n = c.Update(f.link.Read(f.now), f.model);
    int hits = 0;
    for (int i = 0; i < n; ++i) hits += std::strstr(c.line(i), what) != nullptr;
    return hits;
  };
  {
    SCOPED_TRACE("stick lost, then the safe park");
    Feed f;
    CockpitConsole c;
    f.Session(ph::kRunning, "training run 1 of 6");
    f.Track(200, 1.0);
    EXPECT_EQ(said(c, f, "run started"), 1);
    f.now += 10 * kMs;
    f.Setpoints(st::kRunning | st::kStickStale);
    EXPECT_EQ(said(c, f, "the host sees no valid stick"), 1);
    f.now += 10 * kMs;
    f.Setpoints(st::kFault);  // stick_lost: the safe park, no stale bit
    int valid = said(c, f, "valid stick again");
    f.now += 10 * kMs;
    f.Setpoints(st::kFault | st::kFaulted | st::kParked, 6);
    valid += said(c, f, "valid stick again");
    EXPECT_EQ(valid, 0) << "said the stick is valid during the safe park";
  }
  {
    SCOPED_TRACE("stick back during the run");
    Feed f;
    CockpitConsole c;
    f.Session(ph::kRunning, "training run 1 of 6");
    f.Track(200, 1.0);
    said(c, f, "");
    f.now += 10 * kMs;
    f.Setpoints(st::kRunning | st::kStickInvalid);
    EXPECT_EQ(said(c, f, "the host sees no valid stick"), 1);
    f.now += 10 * kMs;
    f.Setpoints(st::kRunning);
    EXPECT_EQ(said(c, f, "the host has a valid stick again"), 1);
  }
}

}  // namespace
}  // namespace cybercue::display
