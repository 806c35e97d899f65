// The host's outputs read by tools other than its own code: a Fast DDS reader
// in this process and Eclipse Cyclone DDS (another vendor, Python) on the
// --dds topics; LCM's lcm-logplayer and LCM's Python EventLog on the --log.
// Everything runs in a private loopback-only network namespace.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "cybercue/io/csv.h"
#include "cybercue/transport/dds_publisher.h"
#include "host/host_test_util.h"

namespace cybercue::testing {
namespace {

namespace st = transport::status;
using transport::SetpointsMsg;
using transport::StateMsg;
const std::string kRef = std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv";

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameState(const StateMsg& a, const StateMsg& b, const std::string& where) {
  EXPECT_EQ(a.utime, b.utime) << where;
  EXPECT_EQ(a.seq, b.seq) << where;
  for (auto [x, y, name] : {std::tuple{a.t, b.t, "t"},
                            {a.ft, b.ft, "ft"},
                            {a.fd, b.fd, "fd"},
                            {a.phi, b.phi, "phi"},
                            {a.e, b.e, "e"},
                            {a.phi_w, b.phi_w, "phi_w"},
                            {a.u, b.u, "u"}})
    EXPECT_TRUE(SameBits(x, y)) << where << " " << name << ": " << x << " vs " << y;
}

void ExpectSameSetpoints(const SetpointsMsg& a, const SetpointsMsg& b, const std::string& where) {
  EXPECT_EQ(a.utime, b.utime) << where;
  EXPECT_EQ(a.seq, b.seq) << where;
  EXPECT_EQ(a.status, b.status) << where;
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(SameBits(a.pose[i], b.pose[i])) << where << " pose[" << i << "]";
    EXPECT_TRUE(SameBits(a.length[i], b.length[i])) << where << " length[" << i << "]";
  }
}

// A Fast DDS reader in this process (inside a namespace of its own) gets the
// host's --dds state and setpoints: all of them, in order, at 100 Hz, equal
// bit for bit to the host's LCM log and to its run CSV. With the shipped
// platform, so the setpoints carry the engage ramp, the run's pose and leg
// lengths, and the park ramp.
TEST(HostPeers, FastDdsReaderMatchesLogAndCsv) {
  ASSERT_TRUE(EnterPrivateNetns());
  ScratchDir d("host_fastdds");
  struct Got {
    std::mutex mu;
    std::vector<StateMsg> state;
    std::vector<SetpointsMsg> setpoints;
    std::vector<int64_t> state_rx_ns;
  } got;
  transport::DdsSubscriber sub(
      transport::DdsOptions{43, true},
      [&](const StateMsg& m) {
        std::lock_guard<std::mutex> l(got.mu);
        got.state.push_back(m);
        got.state_rx_ns.push_back(
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
                .count());
      },
      [&](const SetpointsMsg& m) {
        std::lock_guard<std::mutex> l(got.mu);
        got.setpoints.push_back(m);
      });
  const int rc = RunLocal("$BIN host --condition k1-w0.5 --stick " + kRef +
                              " --duration 1 --lcm-url memq:// --dds --dds-loopback --dds-domain 43 "
                              "--dds-wait-readers 1 --log " +
                              d / "host.lcm" + " --csv " + d / "host.csv" + " > /dev/null 2> " + d / "stderr",
                          d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr");
  EXPECT_EQ(Slurp(d / "stderr").find("--dds-wait-readers"), std::string::npos) << Slurp(d / "stderr");
  const auto log = DecodeLog(d / "host.lcm");
  ASSERT_EQ(log.state.size(), 100u);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {  // reliable: the last samples are already on their way
    {
      std::lock_guard<std::mutex> l(got.mu);
      if (got.setpoints.size() >= log.setpoints.size() && got.state.size() >= log.state.size()) break;
    }
    if (std::chrono::steady_clock::now() > until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::lock_guard<std::mutex> l(got.mu);
  // Count: every message of the run, nothing lost, nothing extra.
  ASSERT_EQ(got.state.size(), log.state.size());
  ASSERT_EQ(got.setpoints.size(), log.setpoints.size());
  for (size_t k = 0; k < got.state.size(); ++k)
    ExpectSameState(got.state[k], log.state[k], "state " + std::to_string(k));
  for (size_t k = 0; k < got.setpoints.size(); ++k)
    ExpectSameSetpoints(got.setpoints[k], log.setpoints[k], "setpoints " + std::to_string(k));
  EXPECT_TRUE(got.setpoints.front().status & st::kEngaging);
  EXPECT_TRUE(got.setpoints.back().status & st::kParked);
  // Values: the run CSV (degrees, shortest round-trip) parses to the same doubles.
  const auto csv = io::ReadCsv(d / "host.csv");
  ASSERT_EQ(csv.Column("e").size(), got.state.size());
  size_t run = 0;
  for (const auto& sp : got.setpoints) {
    if (!(sp.status & st::kRunning)) continue;
    ASSERT_LT(run, got.state.size());
    const auto& s = got.state[run];
    EXPECT_EQ(s.seq, static_cast<int64_t>(run));
    EXPECT_TRUE(SameBits(s.e, csv.Column("e")[run])) << run;
    EXPECT_TRUE(SameBits(s.phi_w, csv.Column("phi_w")[run])) << run;
    EXPECT_TRUE(SameBits(s.u, csv.Column("u")[run])) << run;
    EXPECT_TRUE(SameBits(sp.pose[3], csv.Column("roll")[run])) << run;
    EXPECT_TRUE(SameBits(sp.pose[1], csv.Column("y")[run])) << run;
    constexpr const char* kLegColumns[6] = {"l1", "l2", "l3", "l4", "l5", "l6"};
    for (int i = 0; i < 6; ++i) EXPECT_TRUE(SameBits(sp.length[i], csv.Column(kLegColumns[i])[run])) << run;
    ++run;
  }
  EXPECT_EQ(run, got.state.size());
  // 100 Hz: the sender's stamps advance, and the median gap between them is
  // 10 ms. Not the mean: the loop keeps absolute deadlines, so a late wake-up
  // on a loaded machine is followed by a short gap, but a stall past the next
  // deadline skips deadlines (rt_loop.h), and one 100 ms stall would move the
  // mean of 99 gaps by 1 ms. The samples arrive over about 1 s (99 periods),
  // not in a burst.
  ASSERT_GE(got.state.size(), 2u);
  std::vector<int64_t> gaps_us;
  for (size_t k = 1; k < got.state.size(); ++k) {
    EXPECT_GT(got.state[k].utime, got.state[k - 1].utime) << k;
    gaps_us.push_back(got.state[k].utime - got.state[k - 1].utime);
  }
  std::nth_element(gaps_us.begin(), gaps_us.begin() + gaps_us.size() / 2, gaps_us.end());
  EXPECT_NEAR(static_cast<double>(gaps_us[gaps_us.size() / 2]), 10'000, 1'000);
  const double span_s = (got.state_rx_ns.back() - got.state_rx_ns.front()) * 1e-9;
  EXPECT_GT(span_s, 0.9);
  EXPECT_LT(span_s, 1.5);
}

struct PeerRows {
  std::vector<StateMsg> state;
  std::vector<SetpointsMsg> setpoints;
};
PeerRows ReadPeerCsv(const std::string& path) {
  PeerRows r;
  std::stringstream ss(Slurp(path));
  for (std::string line; std::getline(ss, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    auto dbl = [&](size_t i) { return std::strtod(f.at(i).c_str(), nullptr); };
    if (f.at(0) == "state") {
      EXPECT_EQ(f.size(), 10u) << line;
      StateMsg m;
      m.utime = std::stoll(f.at(1));
      m.seq = std::stoll(f.at(2));
      m.t = dbl(3), m.ft = dbl(4), m.fd = dbl(5), m.phi = dbl(6), m.e = dbl(7), m.phi_w = dbl(8), m.u = dbl(9);
      r.state.push_back(m);
    } else if (f.at(0) == "setpoints") {
      EXPECT_EQ(f.size(), 16u) << line;
      SetpointsMsg m;
      m.utime = std::stoll(f.at(1));
      m.seq = std::stoll(f.at(2));
      for (int i = 0; i < 6; ++i) m.pose[i] = dbl(3 + i), m.length[i] = dbl(9 + i);
      m.status = std::stoi(f.at(15));
      r.setpoints.push_back(m);
    } else {
      ADD_FAILURE() << "bad peer line " << line;
    }
  }
  return r;
}

// Another vendor's DDS reads the topics: scripts/dds_peer_check.py (Eclipse
// Cyclone DDS, Python) subscribes by the -typeros2 type names with the same
// QoS, in a namespace shared with the host. Every sample it gets equals the
// host's LCM log bit for bit, and it gets the whole run.
TEST(HostPeers, CycloneDdsPeerReadsTopics) {
  const std::string py = PeerPython();
  ASSERT_FALSE(py.empty());
  ScratchDir d("host_cyclone");
  const int rc = RunInNetns(py + " " + ScriptsDir() + "/dds_peer_check.py --domain 44 --out " + d / "peer.csv" +
                                " --timeout 30 --ready " + d / "ready" + " > " + d / "peer.out" +
                                " 2>&1 & P=$!\n"
                                // The peer's participant first: the host's initial announcements then
                                // reach it at once (a Cyclone reader that joins later discovers Fast
                                // DDS only at its next periodic announcement, and volatile samples
                                // written before that are gone).
                                "for i in $(seq 300); do [ -e " +
                                d / "ready" +
                                " ] && break; sleep 0.1; done\n"
                                "$BIN host --condition k1-w0.5 --stick " +
                                kRef +
                                " --duration 1 --no-platform --lcm-url memq:// "
                                "--dds --dds-loopback --dds-domain 44 --dds-wait-readers 1 --log " +
                                d / "host.lcm" + " > /dev/null 2> " +
                                d / "stderr"
                                    "; HRC=$?\n"
                                    "wait $P; PRC=$?\n"
                                    "echo $PRC > " +
                                d / "peer.rc" +
                                "\n"
                                "exit $HRC\n",
                            d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr");
  EXPECT_EQ(Slurp(d / "stderr").find("--dds-wait-readers"), std::string::npos) << Slurp(d / "stderr");
  ASSERT_EQ(Slurp(d / "peer.rc"), "0\n") << Slurp(d / "peer.out");
  const auto log = DecodeLog(d / "host.lcm");
  const auto peer = ReadPeerCsv(d / "peer.csv");
  ASSERT_EQ(log.state.size(), 100u);
  ASSERT_EQ(peer.state.size(), log.state.size()) << Slurp(d / "peer.out");
  ASSERT_EQ(peer.setpoints.size(), log.setpoints.size()) << Slurp(d / "peer.out");
  for (size_t k = 0; k < peer.state.size(); ++k)
    ExpectSameState(peer.state[k], log.state[k], "state " + std::to_string(k));
  for (size_t k = 0; k < peer.setpoints.size(); ++k)
    ExpectSameSetpoints(peer.setpoints[k], log.setpoints[k], "setpoints " + std::to_string(k));
  EXPECT_TRUE(peer.setpoints.back().status & st::kParked);
}

// lcm-logplayer (LCM's own tool) plays the host's --log onto udpm:// and
// lcm-logger records it: the capture holds the same events, per channel in
// the same order, byte for byte.
TEST(HostPeers, LcmLogplayerPlaysTheLog) {
  ScratchDir d("host_logplayer");
  const int rc = RunInNetns(
      "set -e\n"
      "$BIN host --condition k1-w0.5 --stick " +
          kRef +
          " --duration 1 --no-platform --lcm-url memq:// "
          "--log " +
          d / "host.lcm" + " > /dev/null 2> " + d / "stderr\n" + StartLcmLogger(d / "capture.lcm") +
          "lcm-logplayer -s 4 " + d / "host.lcm" +
          "\n"
          "sleep 1; kill -INT $L; wait $L || true\n",
      d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr");
  const auto own = DecodeLog(d / "host.lcm");
  const auto cap = DecodeLog(d / "capture.lcm");
  ASSERT_EQ(own.state.size(), 100u);
  auto by_channel = [](const Decoded& x, const std::string& ch) {
    std::vector<std::vector<uint8_t>> out;
    for (const auto& e : x.raw)
      if (e.channel == ch) out.push_back(e.data);
    return out;
  };
  for (const char* ch : {transport::kStateChannel, transport::kSetpointsChannel, transport::kTimingChannel}) {
    const auto a = by_channel(own, ch), b = by_channel(cap, ch);
    ASSERT_EQ(a.size(), b.size()) << ch;
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << ch << " #" << i;
  }
}

// LCM's own Python EventLog (the `lcm` package from PyPI, in the venv) reads
// the host's --log: the same number of events per channel, and the state's
// seq and utime decode from the raw bytes as the C++ reader sees them.
TEST(HostPeers, LcmPythonEventLogReadsTheLog) {
  const std::string py = PeerPython();
  ASSERT_FALSE(py.empty());
  ScratchDir d("host_eventlog");
  const int rc = RunLocal(
      "set -e\n"
      "$BIN host --condition k1-w0.5 --stick " +
          kRef +
          " --duration 1 --no-platform --lcm-url memq:// "
          "--log " +
          d / "host.lcm" + " > /dev/null 2> " + d / "stderr\n" + py + " - " + d / "host.lcm" + " > " + d / "py.out" +
          " <<'EOF'\n"
          "import struct, sys, collections, lcm\n"
          "n = collections.Counter(); seqs = []\n"
          "for ev in lcm.EventLog(sys.argv[1], 'r'):\n"
          "    n[ev.channel] += 1\n"
          "    if ev.channel == 'CYBERCUE_STATE':\n"
          "        # fingerprint (8 bytes), then int64 utime, int64 seq, big-endian\n"
          "        utime, seq = struct.unpack('>qq', ev.data[8:24])\n"
          "        assert ev.timestamp == utime, (ev.timestamp, utime)\n"
          "        seqs.append(seq)\n"
          "assert seqs == list(range(len(seqs))), seqs\n"
          "for ch in sorted(n): print(ch, n[ch])\n"
          "EOF\n",
      d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr") << Slurp(d / "py.out");
  const auto own = DecodeLog(d / "host.lcm");
  std::string want = "CYBERCUE_SETPOINTS " + std::to_string(own.setpoints.size()) + "\nCYBERCUE_STATE " +
                     std::to_string(own.state.size()) + "\n";
  if (!own.timing.empty())
    want = "CYBERCUE_SETPOINTS " + std::to_string(own.setpoints.size()) + "\nCYBERCUE_STATE " +
           std::to_string(own.state.size()) + "\nCYBERCUE_TIMING " + std::to_string(own.timing.size()) + "\n";
  EXPECT_EQ(Slurp(d / "py.out"), want);
}

}  // namespace
}  // namespace cybercue::testing
