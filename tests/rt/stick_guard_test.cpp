#include "cybercue/rt/stick_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cybercue::rt {
namespace {

constexpr int64_t kMs = 1'000'000;

struct Feed {
  StickSample s;
  void Send(double u, int64_t at_ns) {
    ++s.count;
    ++s.seq;
    s.u = u;
    s.arrival_ns = at_ns;
  }
};

TEST(StickGuard, PassesValidSamplesThrough) {
  StickGuard g({0.1, 0.5});
  g.Reset(0);
  Feed f;
  f.Send(0.25, 1 * kMs);
  EXPECT_EQ(g.Update(f.s, true, 2 * kMs), 0.25);
  EXPECT_FALSE(g.stale());
  EXPECT_EQ(g.last_arrival_ns(), 1 * kMs);
  EXPECT_EQ(g.Update(f.s, true, 12 * kMs), 0.25);  // no new sample: held
  EXPECT_EQ(g.last_arrival_ns(), -1);
  EXPECT_EQ(g.counts().received, 1);
}

TEST(StickGuard, RejectsNonFiniteAndHoldsLastValid) {
  StickGuard g({0.1, 0.5});
  g.Reset(0);
  Feed f;
  f.Send(0.3, 0);
  g.Update(f.s, true, 1 * kMs);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), double(INFINITY), -double(INFINITY)}) {
    f.Send(bad, 5 * kMs);
    EXPECT_EQ(g.Update(f.s, true, 6 * kMs), 0.3);
    EXPECT_TRUE(g.rejected_now());
  }
  EXPECT_EQ(g.counts().rejected, 3);
  EXPECT_EQ(g.counts().received, 4);
  EXPECT_FALSE(g.stale());
}

TEST(StickGuard, StaleFadesLinearlyToZeroThenRecovers) {
  StickGuard g({0.1, 0.5});
  g.Reset(0);
  Feed f;
  f.Send(-0.5, 0);
  g.Update(f.s, true, 0);
  int64_t t = 0;
  double prev = -0.5;
  for (; t <= 100 * kMs; t += 10 * kMs) EXPECT_EQ(g.Update(f.s, true, t), -0.5);
  EXPECT_FALSE(g.stale());
  // Past the timeout: stale, |u| falls at 0.5/0.5 s = 1 rad/s.
  for (; t <= 700 * kMs; t += 10 * kMs) {
    const double u = g.Update(f.s, true, t);
    EXPECT_TRUE(g.stale());
    EXPECT_GE(u, prev - 1e-15);
    EXPECT_LE(u, 0.0);
    prev = u;
  }
  EXPECT_EQ(prev, 0.0);
  EXPECT_EQ(g.counts().stale_events, 1);
  f.Send(0.1, t);
  EXPECT_EQ(g.Update(f.s, true, t), 0.1);
  EXPECT_FALSE(g.stale());
}

TEST(StickGuard, NothingReceivedGoesStaleAtZero) {
  StickGuard g({0.1, 0.5});
  g.Reset(0);
  StickSample none;
  EXPECT_EQ(g.Update(none, true, 50 * kMs), 0.0);
  EXPECT_FALSE(g.stale());
  EXPECT_EQ(g.Update(none, true, 150 * kMs), 0.0);
  EXPECT_TRUE(g.stale());
}

TEST(StickGuard, NanOnlyStreamGoesStale) {
  StickGuard g({0.1, 0.0});
  g.Reset(0);
  Feed f;
  f.Send(0.2, 0);
  g.Update(f.s, true, 0);
  for (int64_t t = 10 * kMs; t <= 200 * kMs; t += 10 * kMs) {
    f.Send(std::numeric_limits<double>::quiet_NaN(), t);
    const double u = g.Update(f.s, true, t);
    if (t <= 100 * kMs)
      EXPECT_EQ(u, 0.2);
    else
      EXPECT_EQ(u, 0.0);  // fade_time 0: straight to 0
  }
  EXPECT_TRUE(g.stale());
}

TEST(LatestSample, ReadsWhatWasWritten) {
  LatestSample slot;
  StickSample s;
  ASSERT_TRUE(slot.Read(s));
  EXPECT_EQ(s.seq, -1);
  slot.Write({7, 123, 456, 0.5, 1});
  ASSERT_TRUE(slot.Read(s));
  EXPECT_EQ(s.seq, 7);
  EXPECT_EQ(s.utime, 123);
  EXPECT_EQ(s.arrival_ns, 456);
  EXPECT_EQ(s.u, 0.5);
  EXPECT_EQ(s.count, 1);
}

}  // namespace
}  // namespace cybercue::rt
