#include "cybercue/transport/lcm_bus.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "cybercue/error.h"

namespace cybercue::transport {
namespace {

TEST(LcmBus, MemqStickRoundTrip) {
  LcmBus bus("memq://");
  StickMsg got;
  int n = 0;
  bus.SubscribeStick([&](const StickMsg* m, const void*, int) {
    ASSERT_NE(m, nullptr);
    got = *m;
    ++n;
  });
  StickMsg m{1234567, 42, -3.25};
  ASSERT_EQ(bus.Publish(m), 0);
  ASSERT_GT(bus.Handle(100), 0);
  EXPECT_EQ(n, 1);
  EXPECT_EQ(got.utime, 1234567);
  EXPECT_EQ(got.seq, 42);
  EXPECT_EQ(got.u, -3.25);
  // NaN travels as NaN: rejecting it is the host's job.
  m.u = std::numeric_limits<double>::quiet_NaN();
  bus.Publish(m);
  ASSERT_GT(bus.Handle(100), 0);
  EXPECT_TRUE(std::isnan(got.u));
}

TEST(LcmBus, MemqOutputsRoundTrip) {
  LcmBus bus("memq://");
  StateMsg s;
  SetpointsMsg p;
  TimingMsg t;
  bus.SubscribeState([&](const StateMsg& m) { s = m; });
  bus.SubscribeSetpoints([&](const SetpointsMsg& m) { p = m; });
  bus.SubscribeTiming([&](const TimingMsg& m) { t = m; });
  StateMsg s0{1, 2, 0.02, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  SetpointsMsg p0;
  p0.utime = 3;
  p0.seq = 4;
  for (int i = 0; i < 6; ++i) {
    p0.pose[i] = i * 1.5;
    p0.length[i] = 1.0 + i;
  }
  p0.status = status::kStickStale | status::kRunning;
  TimingMsg t0{5, 6, 7, 8.5, 9.5, 10.5, 11.5};
  bus.Publish(s0);
  bus.Publish(p0);
  bus.Publish(t0);
  for (int i = 0; i < 3; ++i) ASSERT_GT(bus.Handle(100), 0);
  EXPECT_EQ(s.seq, 2);
  EXPECT_EQ(s.u, 0.6);
  EXPECT_EQ(s.phi_w, 0.5);
  EXPECT_EQ(p.pose[5], 7.5);
  EXPECT_EQ(p.length[0], 1.0);
  EXPECT_EQ(p.status, status::kStickStale | status::kRunning);
  EXPECT_EQ(t.overruns, 7);
  EXPECT_EQ(t.step_time_p99_us, 11.5);
}

TEST(LcmBus, BadUrlIsAnInputError) {
  try {
    LcmBus bus("bogus://nothing");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--lcm-url bogus://nothing: not an LCM URL"), std::string::npos);
  }
}

TEST(LcmLog, WritesAndReadsBack) {
  const std::string path =
      std::filesystem::temp_directory_path() / ("cybercue_log_test_" + std::to_string(getpid()) + ".lcm");
  {
    LcmLogWriter w(path);
    uint8_t buf[kMaxEncoded];
    for (int k = 0; k < 10; ++k) {
      StateMsg s;
      s.seq = k;
      s.u = k * 0.5;
      const int n = Encode(s, buf, sizeof buf);
      ASSERT_GT(n, 0);
      w.Write(kStateChannel, 1000 + k, buf, n);
    }
    w.Flush();
    EXPECT_EQ(w.events(), 10);
  }
  const auto ev = ReadLcmLog(path);
  ASSERT_EQ(ev.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(ev[k].channel, kStateChannel);
    EXPECT_EQ(ev[k].utime, 1000 + k);
    StateMsg s;
    ASSERT_TRUE(Decode(ev[k].data.data(), static_cast<int>(ev[k].data.size()), s));
    EXPECT_EQ(s.seq, k);
    EXPECT_EQ(s.u, k * 0.5);
  }
  // A state message does not decode as setpoints (LCM type hash).
  SetpointsMsg wrong;
  EXPECT_FALSE(Decode(ev[0].data.data(), static_cast<int>(ev[0].data.size()), wrong));
  std::filesystem::remove(path);
}

TEST(LcmLog, UnwritablePathNamesTheFlag) {
  try {
    LcmLogWriter w("/nonexistent-dir/run.lcm");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--log /nonexistent-dir/run.lcm"), std::string::npos);
  }
}

}  // namespace
}  // namespace cybercue::transport
