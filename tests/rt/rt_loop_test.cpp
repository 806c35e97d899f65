#include "cybercue/rt/rt_loop.h"

#include <gtest/gtest.h>

#include "cybercue/error.h"

namespace cybercue::rt {
namespace {

TEST(RtLoop, RejectsBadRates) {
  EXPECT_THROW(RtLoop(0.0), InputError);
  EXPECT_THROW(RtLoop(1001.0), InputError);
  EXPECT_THROW(RtLoop(-5.0), InputError);
  EXPECT_EQ(RtLoop(1000.0).period_ns(), 1'000'000);
  EXPECT_EQ(RtLoop(100.0).period_ns(), 10'000'000);
}

// 100 Hz on absolute deadlines: 100 ticks take 1 s (+ generous noise bound),
// the deadlines are exactly one period apart and nothing wakes early.
TEST(RtLoop, RunsOnAbsoluteDeadlines) {
  RtLoop loop(100.0);
  int64_t first = 0, last = 0, prev_deadline = 0;
  bool early = false, spaced = true;
  const int64_t t0 = MonotonicNs();
  loop.Run(
      [&](const TickInfo& ti) noexcept {
        if (ti.k == 0)
          first = ti.deadline_ns;
        else if (ti.deadline_ns - prev_deadline != loop.period_ns() && !ti.prev_overrun)
          spaced = false;
        if (ti.wake_ns < ti.deadline_ns) early = true;
        prev_deadline = last = ti.deadline_ns;
        return true;
      },
      100);
  const int64_t elapsed = MonotonicNs() - t0;
  EXPECT_FALSE(early);
  EXPECT_TRUE(spaced);
  EXPECT_GE(last - first, 99 * loop.period_ns());
  EXPECT_GE(elapsed, 1'000'000'000 - 1);
  EXPECT_LT(elapsed, 3'000'000'000);  // sanity only: shared machines are noisy
  EXPECT_EQ(loop.stats().Summary().ticks, 100);
}

// An overrun skips to the next future deadline instead of bursting.
TEST(RtLoop, OverrunSkipsToNextDeadline) {
  RtLoop loop(200.0);  // 5 ms
  int64_t prev_deadline = 0;
  int64_t gap_after_overrun = 0;
  loop.Run(
      [&](const TickInfo& ti) noexcept {
        if (ti.k == 3) gap_after_overrun = ti.deadline_ns - prev_deadline;
        prev_deadline = ti.deadline_ns;
        if (ti.k == 2) RtLoop::SleepUntil(MonotonicNs() + 12'000'000);  // 12 ms of "work"
        return true;
      },
      6);
  const auto s = loop.stats().Summary();
  EXPECT_GE(s.overruns, 1);
  EXPECT_GE(s.skipped_deadlines, 2);
  EXPECT_GE(gap_after_overrun, 3 * loop.period_ns());  // deadlines were skipped, not burst
  EXPECT_EQ(gap_after_overrun % loop.period_ns(), 0);
}

TEST(RtLoop, StopRequestEndsTheLoop) {
  RtLoop loop(1000.0);
  int64_t n = 0;
  loop.Run([&](const TickInfo&) noexcept {
    if (++n == 5) loop.RequestStop();
    return true;
  });
  EXPECT_EQ(n, 5);
}

}  // namespace
}  // namespace cybercue::rt
