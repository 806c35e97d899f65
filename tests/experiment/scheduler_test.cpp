// The experiment's scheduler (experiment/scheduler.h): every task runs
// exactly once whatever the thread count, the first exception comes back and
// stops further tasks.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <stdexcept>
#include <vector>

#include "cybercue/experiment/scheduler.h"

namespace cybercue::experiment {
namespace {

class Jobs : public ::testing::TestWithParam<int> {};

TEST_P(Jobs, EveryTaskRunsExactlyOnce) {
  constexpr size_t kN = 257;
  std::vector<std::atomic<int>> count(kN);
  RunParallel(kN, GetParam(), [&](size_t i) { ++count[i]; });
  for (size_t i = 0; i < kN; ++i) EXPECT_EQ(count[i].load(), 1) << i;
}

TEST_P(Jobs, FirstExceptionIsRethrownAndStopsTheRest) {
  constexpr size_t kN = 1000;
  constexpr size_t kFail = 10;
  std::atomic<size_t> ran{0};
  std::atomic<bool> thrown{false};
  EXPECT_THROW(RunParallel(kN, GetParam(),
                           [&](size_t i) {
                             ++ran;
                             if (i == kFail) {
                               thrown = true;
                               throw std::runtime_error("unit 10");
                             }
                             // Later tasks wait for the failure, then take a while,
                             // so the pool has seen it before they could run out.
                             if (i > kFail) {
                               while (!thrown) std::this_thread::yield();
                               std::this_thread::sleep_for(std::chrono::milliseconds(1));
                             }
                           }),
               std::runtime_error);
  if (GetParam() == 1) {
    EXPECT_EQ(ran.load(), kFail + 1);  // in order, nothing after the failure
  } else {
    EXPECT_LT(ran.load(), kN);  // the rest was not started
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, Jobs, ::testing::Values(1, 2, 3, 8));

TEST(ResolveJobs, ClampsToTheTasks) {
  EXPECT_EQ(ResolveJobs(4, 2), 2);
  EXPECT_EQ(ResolveJobs(1, 10), 1);
  EXPECT_EQ(ResolveJobs(3, 0), 1);
  EXPECT_GE(ResolveJobs(0, 1000), 1);  // all cores
  EXPECT_NO_THROW(RunParallel(0, 2, [](size_t) { FAIL(); }));
}

}  // namespace
}  // namespace cybercue::experiment
