#include "cybercue/transport/dds_publisher.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <mutex>
#include <thread>
#include <vector>

#include "host/host_test_util.h"

namespace cybercue::transport {
namespace {

using Clock = std::chrono::steady_clock;

struct Received {
  std::mutex mu;
  std::vector<StateMsg> states;
  std::vector<SetpointsMsg> sps;
  size_t state_count() {
    std::lock_guard<std::mutex> l(mu);
    return states.size();
  }
};

DdsSubscriber MakeSubscriber(const DdsOptions& o, Received& r) {
  return DdsSubscriber(
      o,
      [&r](const StateMsg& m) {
        std::lock_guard<std::mutex> l(r.mu);
        r.states.push_back(m);
      },
      [&r](const SetpointsMsg& m) {
        std::lock_guard<std::mutex> l(r.mu);
        r.sps.push_back(m);
      });
}

// Both sides of discovery: the writer has matched the reader AND the reader
// the writer. Waiting on the writer's side alone is not enough: on a loaded
// machine the reader's side came later, and the samples written in between
// arrived only as repairs from the writer's 10-deep history (CI got 10 of
// 20 when this test waited on the writer's side alone).
bool WaitForBothSides(const DdsPublisher& pub, const DdsSubscriber& sub, Clock::time_point deadline) {
  auto matched = [&] {
    return pub.matched_state() >= 1 && pub.matched_setpoints() >= 1 && sub.matched_state() >= 1 &&
           sub.matched_setpoints() >= 1;
  };
  while (!matched() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return matched();
}

StateMsg State(int k) {
  StateMsg s;
  s.seq = k;
  s.e = 0.25 * k;
  return s;
}

// Publisher and subscriber in one process, both restricted to UDPv4 on
// 127.0.0.1, on a domain of this test's own.
TEST(Dds, LoopbackStateAndSetpoints) {
  ASSERT_NE(getenv("SKIP_DEFAULT_XML_FILE"), nullptr) << "run with SKIP_DEFAULT_XML_FILE=1";
  const DdsOptions o{41, true};
  Received got;
  DdsSubscriber sub = MakeSubscriber(o, got);
  DdsPublisher pub(o);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  ASSERT_TRUE(WaitForBothSides(pub, sub, deadline))
      << "no DDS match on loopback within 10 s: writer side " << pub.matched_state() << "/" << pub.matched_setpoints()
      << ", reader side " << sub.matched_state() << "/" << sub.matched_setpoints();
  for (int k = 0; k < 20; ++k) {
    SetpointsMsg p;
    p.seq = k;
    p.pose[3] = -1.0 * k;
    p.length[5] = 1.5;
    p.status = status::kRunning;
    ASSERT_TRUE(pub.Publish(State(k)));
    ASSERT_TRUE(pub.Publish(p));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  while (Clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> l(got.mu);
      if (got.states.size() >= 20 && got.sps.size() >= 20) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::lock_guard<std::mutex> l(got.mu);
  ASSERT_EQ(got.states.size(), 20u);  // reliable: nothing lost
  ASSERT_EQ(got.sps.size(), 20u);
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(got.states[k].seq, k);
    EXPECT_EQ(got.states[k].e, 0.25 * k);
    EXPECT_EQ(got.sps[k].pose[3], -1.0 * k);
    EXPECT_EQ(got.sps[k].length[5], 1.5);
    EXPECT_EQ(got.sps[k].status, status::kRunning);
  }
}

// A network outage while the host publishes at 100 Hz: the writer's
// transport drops every user-data packet (samples and their repairs; not
// discovery, heartbeats or acknacks) for `outage` samples. Reliable
// delivery can repair only what is still in the writer's keep-last history
// (keep-last 10, kHistoryDepth in dds_publisher.cpp), so the reader
// must end with every sample when the outage plus what follows it fits the
// history, and otherwise lose only the oldest samples of the outage, at least
// outage - 10 of them; the rest in order.
class DdsOutage : public ::testing::TestWithParam<int> {};

TEST_P(DdsOutage, RepairsComeFromTheHistory) {
  ASSERT_NE(getenv("SKIP_DEFAULT_XML_FILE"), nullptr) << "run with SKIP_DEFAULT_XML_FILE=1";
  // The test transport does not bind to an interface list the way
  // loopback_only does; a namespace with only lo keeps every packet local.
  ASSERT_TRUE(cybercue::testing::EnterPrivateNetns());
  // Two participants of one process would hand samples over in memory,
  // past the transport; this process's participants talk over UDP.
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);

  constexpr int kHistory = 10;  // dds_publisher.cpp kHistoryDepth
  constexpr int kBefore = 20;
  constexpr int kAfter = 5;
  const int outage = GetParam();
  std::atomic<bool> down{false};  // declared first: outlives the participant's transport
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->drop_data_messages_filter_ = [&down](eprosima::fastrtps::rtps::CDRMessage_t&) { return down.load(); };
  DdsOptions wo{45, true};
  wo.transport = udp;
  const DdsOptions ro{45, true};
  Received got;
  DdsSubscriber sub = MakeSubscriber(ro, got);
  DdsPublisher pub(wo);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  ASSERT_TRUE(WaitForBothSides(pub, sub, deadline));

  const int total = kBefore + outage + kAfter;
  for (int k = 0; k < total; ++k) {
    down = k >= kBefore && k < kBefore + outage;
    ASSERT_TRUE(pub.Publish(State(k)));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  down = false;
  // The writer repairs when the reader asks, after it sees the gap (the
  // first sample after the outage) or the writer's next heartbeat (Fast DDS:
  // every 3 s). What is still in the history then is repaired: the last 10
  // written, so at least outage - 10 of the outage are lost, and, if the
  // request comes only after all kAfter samples, up to outage + kAfter - 10.
  const int min_lost = std::max(0, outage - kHistory);
  const int max_lost = std::max(0, outage + kAfter - kHistory);
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (got.state_count() < static_cast<size_t>(total - max_lost) && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // repairs still on their way
  std::lock_guard<std::mutex> l(got.mu);
  std::string seqs;
  for (const auto& m : got.states) seqs += std::to_string(m.seq) + " ";
  const std::string what =
      "outage of " + std::to_string(outage) + " samples, history " + std::to_string(kHistory) + "; got seq " + seqs;
  ASSERT_GE(got.states.size(), static_cast<size_t>(total - max_lost)) << what;
  ASSERT_LE(got.states.size(), static_cast<size_t>(total - min_lost)) << what;
  // In order and without repeats: the first kBefore, then one unbroken run
  // to the last sample written (the lost ones are the oldest of the outage).
  const int lost = total - static_cast<int>(got.states.size());
  for (size_t i = 0; i < got.states.size(); ++i) {
    const int k = static_cast<int>(i) < kBefore ? static_cast<int>(i) : static_cast<int>(i) + lost;
    ASSERT_EQ(got.states[i].seq, k) << i << ": " << what;
    EXPECT_EQ(got.states[i].e, 0.25 * k) << i;
  }
}

// 5: with the 5 after it, within the history: nothing lost. 30: 20 to 25
// lost (a deeper history, or keep-all, would lose fewer; best effort, all 30).
INSTANTIATE_TEST_SUITE_P(Outages, DdsOutage, ::testing::Values(5, 30));

}  // namespace
}  // namespace cybercue::transport
