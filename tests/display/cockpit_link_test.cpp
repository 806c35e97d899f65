// The cockpit's link rules (what "running", "stale" and "fault" mean) on
// synthetic arrival times, and the lock-free latest-value slot under a
// concurrent writer.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "cybercue/display/cockpit_link.h"
#include "cybercue/display/latest_value.h"

namespace cybercue::display {
namespace {

namespace st = transport::status;
constexpr int64_t kMs = 1'000'000;

transport::StateMsg State(double e_deg, int64_t seq) {
  transport::StateMsg m;
  m.e = e_deg;
  m.seq = seq;
  return m;
}
transport::SetpointsMsg Setpoints(int32_t status) {
  transport::SetpointsMsg m;
  m.status = status;
  return m;
}
transport::SessionMsg Session(int32_t phase, const char* text = "") {
  transport::SessionMsg m;
  m.phase = phase;
  m.text = text;
  m.score = NAN;
  return m;
}

TEST(CockpitLink, NothingYet) {
  CockpitLink link;
  const auto s = link.Read(5 * kMs);
  EXPECT_FALSE(s.has_state || s.running || s.stale || s.fault || s.has_session);
  DisplayModel m;
  FillModel(s, m);
  EXPECT_FALSE(m.has_state);
  EXPECT_STRNE(m.status_text, "");  // "waiting for the host"
}

// State stops mid-run: stale after more than 200 ms, not at 200 ms; fresh
// state clears it. e arrives in degrees and the model holds radians.
TEST(CockpitLink, StaleWhenStateStopsDuringARun) {
  CockpitLink link;
  const int64_t t0 = 1000 * kMs;
  link.OnSetpoints(Setpoints(st::kRunning | st::kNoPlatform), t0);
  link.OnState(State(12.5, 0), t0);
  auto s = link.Read(t0 + 10 * kMs);
  EXPECT_TRUE(s.running);
  EXPECT_FALSE(s.stale);
  EXPECT_EQ(s.state.count, 1);
  DisplayModel m;
  FillModel(s, m);
  EXPECT_DOUBLE_EQ(m.e, 12.5 * std::numbers::pi / 180.0);
  EXPECT_FALSE(link.Read(t0 + kStaleNs).stale);
  EXPECT_TRUE(link.Read(t0 + kStaleNs + 1).stale);
  // Setpoints without state do not keep it fresh (the display needs state).
  link.OnSetpoints(Setpoints(st::kRunning), t0 + 250 * kMs);
  EXPECT_TRUE(link.Read(t0 + 260 * kMs).stale);
  link.OnState(State(1.0, 1), t0 + 300 * kMs);
  s = link.Read(t0 + 310 * kMs);
  EXPECT_FALSE(s.stale);
  EXPECT_EQ(s.state.count, 2);
}

// The host's normal end (parking or parked setpoints) ends the run: no stale
// warning however long the silence after it.
TEST(CockpitLink, NormalEndIsNotStale) {
  for (int32_t end_bit : {st::kParked, st::kParking}) {
    CockpitLink link;
    link.OnState(State(1, 0), 0);
    link.OnSetpoints(Setpoints(end_bit), 10 * kMs);
    const auto s = link.Read(10'000 * kMs);
    EXPECT_FALSE(s.running);
    EXPECT_FALSE(s.stale);
    EXPECT_TRUE(s.has_state);
  }
}

// The longest silence during a run, against silences laid out by hand: the
// wait for the first state after the run's start, a gap between states, the
// gap before the message that ends the run, and none between runs.
TEST(CockpitLink, StateGapMaxIsTheLongestSilenceInARun) {
  struct Case {
    const char* what;
    int64_t first_state_ms, mid_gap_ms, end_gap_ms, expected_ms;
  };
  for (const Case c : {Case{"first state late", 240, 30, 10, 240}, Case{"gap between states", 10, 230, 10, 230},
                       Case{"silence before the end", 10, 30, 260, 260}, Case{"no long silence", 10, 10, 10, 10}}) {
    SCOPED_TRACE(c.what);
    CockpitLink link;
    int64_t t = 1000 * kMs;
    link.OnSetpoints(Setpoints(st::kRunning), t);
    t += c.first_state_ms * kMs;
    link.OnState(State(0, 0), t);
    for (int k = 1; k < 5; ++k) link.OnState(State(0, k), t += 10 * kMs);
    link.OnState(State(0, 5), t += c.mid_gap_ms * kMs);
    link.OnSetpoints(Setpoints(st::kParking), t += c.end_gap_ms * kMs);
    EXPECT_EQ(link.Read(t).state_gap_max_ns, c.expected_ms * kMs);
    // A long pause between runs is not a silence in a run; the next run's
    // 10 ms spacing leaves the maximum where it was.
    t += 5000 * kMs;
    link.OnSetpoints(Setpoints(st::kRunning), t);
    for (int k = 0; k < 3; ++k) link.OnState(State(0, k), t += 10 * kMs);
    EXPECT_EQ(link.Read(t).state_gap_max_ns, c.expected_ms * kMs);
  }
}

// Running setpoints without any state: stale 200 ms after the run began
// (the state messages are being lost).
TEST(CockpitLink, RunningSetpointsButNoState) {
  CockpitLink link;
  link.OnSetpoints(Setpoints(st::kEngaging), 0);
  EXPECT_FALSE(link.Read(1000 * kMs).running);  // engaging: no state expected yet
  EXPECT_FALSE(link.Read(1000 * kMs).stale);
  link.OnSetpoints(Setpoints(st::kRunning), 1000 * kMs);
  EXPECT_TRUE(link.Read(1100 * kMs).running);
  EXPECT_FALSE(link.Read(1100 * kMs).stale);
  EXPECT_TRUE(link.Read(1201 * kMs).stale);
}

// A new run after an old one: the old state's age does not count.
TEST(CockpitLink, NewRunStartsFresh) {
  CockpitLink link;
  link.OnState(State(1, 0), 0);
  link.OnSetpoints(Setpoints(st::kParked), 10 * kMs);
  link.OnSetpoints(Setpoints(st::kRunning), 5000 * kMs);
  EXPECT_FALSE(link.Read(5100 * kMs).stale);
  EXPECT_TRUE(link.Read(5201 * kMs).stale);
}

// The session: RUNNING with a silent host is stale; any other phase ends the
// run. Its text and numbers reach the model.
TEST(CockpitLink, SessionPhases) {
  CockpitLink link;
  auto run = Session(transport::session_phase::kRunning, "training run 3 of 6");
  run.condition = "k1-w0.5";
  run.run = 3;
  run.runs = 6;
  link.OnSession(run, 0);
  auto s = link.Read(100 * kMs);
  EXPECT_TRUE(s.running);
  EXPECT_FALSE(s.stale);
  EXPECT_TRUE(link.Read(201 * kMs).stale);  // neither state nor setpoints
  link.OnSetpoints(Setpoints(st::kEngaging), 150 * kMs);
  EXPECT_FALSE(link.Read(300 * kMs).stale);  // the host is alive, engaging
  link.OnState(State(2, 0), 400 * kMs);
  EXPECT_FALSE(link.Read(450 * kMs).stale);
  DisplayModel m;
  FillModel(link.Read(450 * kMs), m);
  EXPECT_STREQ(m.session_text, "training run 3 of 6");
  EXPECT_STREQ(m.condition, "k1-w0.5");
  EXPECT_EQ(m.run, 3);
  EXPECT_EQ(m.runs, 6);
  EXPECT_TRUE(std::isnan(m.score));
  // The session says the run is over: no stale warning after that.
  auto score = Session(transport::session_phase::kScore, "score");
  score.score = 1.5;
  link.OnSession(score, 500 * kMs);
  s = link.Read(5000 * kMs);
  EXPECT_FALSE(s.running);
  EXPECT_FALSE(s.stale);
  FillModel(s, m);
  EXPECT_EQ(m.phase, transport::session_phase::kScore);
  EXPECT_DOUBLE_EQ(m.score, 1.5);
  // A session message older than a second no longer makes state expected.
  link.OnSession(Session(transport::session_phase::kRunning), 6000 * kMs);
  EXPECT_TRUE(link.Read(6201 * kMs).stale);
  EXPECT_FALSE(link.Read(6000 * kMs + kSessionFreshNs + 1).stale);
}

// A long session text is cut to the model's field, never overrun.
TEST(CockpitLink, LongSessionTextIsCut) {
  CockpitLink link;
  link.OnSession(Session(transport::session_phase::kBreak, std::string(500, 'x').c_str()), 0);
  DisplayModel m;
  FillModel(link.Read(0), m);
  EXPECT_EQ(std::string(m.session_text), std::string(kModelTextMax - 1, 'x'));
}

// The fault bit (512, STATUS_FAULT) shows while set, clears when a setpoints
// message without it arrives.
TEST(CockpitLink, FaultBit) {
  CockpitLink link;
  link.OnSetpoints(Setpoints(st::kRunning | transport::status::kFault), 0);
  auto s = link.Read(1 * kMs);
  EXPECT_TRUE(s.fault);
  DisplayModel m;
  FillModel(s, m);
  EXPECT_TRUE(m.fault);
  EXPECT_STRNE(m.fault_text, "");
  link.OnSetpoints(Setpoints(st::kRunning), 2 * kMs);
  FillModel(link.Read(3 * kMs), m);
  EXPECT_FALSE(m.fault);
  EXPECT_STREQ(m.fault_text, "");
}

// The latched bit alone, or a fault code alone, is a fault too; the code is
// named through the function the cockpit passes.
TEST(CockpitLink, FaultedBitAndFaultCode) {
  CockpitLink link;
  auto sp = Setpoints(st::kFaulted | st::kParked);
  sp.fault = 6;
  link.OnSetpoints(sp, 0);
  const auto s = link.Read(1 * kMs);
  EXPECT_TRUE(s.fault);
  EXPECT_FALSE(s.running);  // the run ended (parked)
  EXPECT_EQ(s.fault_code, 6);
  DisplayModel m;
  FillModel(s, m, [](int32_t c) { return c == 6 ? "stick_lost" : "?"; });
  EXPECT_STREQ(m.fault_text, "fault 6 (stick_lost): platform parked, fault latched");
  FillModel(s, m);
  EXPECT_STREQ(m.fault_text, "fault 6: platform parked, fault latched");
  // A fault ends the run: the state's silence after it is not "stale".
  CockpitLink f;
  f.OnState(State(1, 0), 0);
  f.OnSetpoints(Setpoints(st::kFault | st::kNoPlatform), 10 * kMs);
  auto last = State(1, 1);  // the faulting tick's own state, after its setpoints
  last.status = st::kFault | st::kNoPlatform;
  f.OnState(last, 11 * kMs);
  EXPECT_FALSE(f.Read(5000 * kMs).stale);
  EXPECT_TRUE(f.Read(5000 * kMs).fault);
  auto code_only = Setpoints(st::kRunning);
  code_only.fault = 3;
  link.OnSetpoints(code_only, 2 * kMs);
  EXPECT_TRUE(link.Read(3 * kMs).fault);
}

// A reader never sees a value torn between two writes: every field of the
// value it reads is derived from one counter.
struct Wide {
  int64_t k;
  double a[20];
  int64_t check;
};
TEST(LatestValue, NeverTornUnderAConcurrentWriter) {
  LatestValue<Wide> slot;
  Wide w{};
  EXPECT_FALSE(slot.Read(w));
  constexpr int64_t kWrites = 200'000;
  std::thread writer([&] {
    for (int64_t k = 1; k <= kWrites; ++k) {
      Wide v;
      v.k = k;
      for (int i = 0; i < 20; ++i) v.a[i] = static_cast<double>(k * (i + 1));
      v.check = -k;
      slot.Write(v);
    }
  });
  int64_t reads = 0, last = 0;
  while (last < kWrites) {
    Wide v;
    if (!slot.Read(v)) continue;
    ++reads;
    ASSERT_EQ(v.check, -v.k);
    for (int i = 0; i < 20; ++i) ASSERT_EQ(v.a[i], static_cast<double>(v.k * (i + 1)));
    ASSERT_GE(v.k, last);  // newest only, never older than what was seen
    last = v.k;
  }
  writer.join();
  EXPECT_GT(reads, 0);
  EXPECT_EQ(slot.writes(), static_cast<uint64_t>(kWrites));
}

}  // namespace
}  // namespace cybercue::display
