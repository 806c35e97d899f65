#include "cybercue/rt/timing_stats.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace cybercue::rt {
namespace {

TEST(Histogram, PercentilesAtBucketResolution) {
  Histogram h;
  EXPECT_EQ(h.PercentileUs(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) h.Record(i * 1000LL + 500);  // 1.5 .. 100.5 us
  EXPECT_EQ(h.count(), 100);
  EXPECT_DOUBLE_EQ(h.PercentileUs(0.5), 51.0);  // 50.5 us lies in [50, 51)
  EXPECT_DOUBLE_EQ(h.PercentileUs(0.99), 100.0);
  EXPECT_DOUBLE_EQ(h.max_us(), 100.5);
  EXPECT_DOUBLE_EQ(h.PercentileUs(1.0), 100.5);  // capped at the exact max
}

TEST(Histogram, CoarseRanges) {
  Histogram h;
  h.Record(5'432'000);                            // 5.432 ms -> 10 us bucket [5430, 5440)
  EXPECT_DOUBLE_EQ(h.PercentileUs(0.5), 5432.0);  // capped by max
  h.Record(50'000'000);                           // 50 ms
  h.Record(20'000'000'000LL);                     // 20 s: the last bucket
  EXPECT_DOUBLE_EQ(h.max_us(), 20e6);
  EXPECT_GT(h.PercentileUs(1.0), 1e6);
}

TEST(TimingJson, HasExactlyTheIssueKeys) {
  TimingStats s;
  s.Record(10'000, 2'000, false, 0);
  s.Record(30'000, 4'000, true, 2);
  const auto sum = s.Summary();
  EXPECT_EQ(sum.ticks, 2);
  EXPECT_EQ(sum.overruns, 1);
  EXPECT_EQ(sum.skipped_deadlines, 2);
  const std::string j = TimingJson(sum);
  EXPECT_NE(j.find("\"ticks\": 2"), std::string::npos) << j;
  EXPECT_NE(j.find("\"overruns\": 1"), std::string::npos) << j;
  EXPECT_NE(j.find("\"wake_latency_us\": {\"p50\": 11.000, \"p99\": 30.000, \"max\": 30.000}"), std::string::npos) << j;
  // 2 us lies in the bucket [2, 3): percentiles report its upper edge.
  EXPECT_NE(j.find("\"step_time_us\": {\"p50\": 3.000, \"p99\": 4.000, \"max\": 4.000}"), std::string::npos) << j;
}

}  // namespace
}  // namespace cybercue::rt
