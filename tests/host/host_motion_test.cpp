// cybercue host --motion fgnetfdm://: the binary in a private network
// namespace, fed FGNetFDM packets over loopback by
// tests/host/data/send_fgnetfdm.py (the host binds first). Checked against
// `cybercue cue`, a second path through the chain: cue on the host CSV's
// t,fx,fy,fz,p,q,r (--specific-force total) gives the host's setpoints bit
// for bit, through a stale fade; and the safety: a lost stream faults
// motion_lost with a safe park, an unknown packet version and a port that
// cannot be bound are one line and exit 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <atomic>
#include <chrono>
#include <thread>

#include "cybercue/transport/dds_motion.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/units.h"
#include "host_test_util.h"

namespace cybercue::testing {
namespace {

constexpr double kG = 9.80665;

std::string Sender() { return std::string(CYBERCUE_CONFIG_DIR) + "/../tests/host/data/send_fgnetfdm.py"; }

// The script prefix: waits until the host has bound UDP port 45123.
std::string WaitBound() {
  return "for i in $(seq 1 200); do grep -q ':B043 ' /proc/net/udp && break; sleep 0.05; done\n";
}

struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  int Col(const std::string& n) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
};
Csv ReadCsv(const std::string& path) {
  Csv c;
  std::ifstream f(path);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) v.push_back(x);
    return v;
  };
  if (std::getline(f, line)) c.names = split(line);
  while (std::getline(f, line))
    if (!line.empty() && line[0] != '#') c.rows.push_back(split(line));
  return c;
}

// The host's pose, legs and `limited` equal cue's to the last printed digit
// (shortest round-trip decimals: equal text is equal doubles), through a
// stale gap of 0.6 s that fades the motion to neutral and back.
TEST(HostMotion, CueOnTheCsvReproducesTheSetpointsThroughAStaleFade) {
  ScratchDir dir("host_motion_cue");
  // The classical chain with the pilot 2 m ahead of and 0.5 m above the
  // point the motion is given at: the reference-point transfer then uses the
  // angular acceleration, which the host must form as cue does.
  {
    std::ifstream in(std::string(CYBERCUE_CONFIG_DIR) + "/washout/classical.yaml");
    std::ofstream out(dir / "chain.yaml");
    std::string line;
    bool replaced = false;
    while (std::getline(in, line)) {
      if (line.find("  aircraft: [0.0, 0.0, 0.0]") == 0) {
        line = "  aircraft: [2.0, 0.0, -0.5]";
        replaced = true;
      }
      out << line << "\n";
    }
    ASSERT_TRUE(replaced);
  }
  const std::string chain = dir / "chain.yaml";
  const std::string script =
      "set -e\n$BIN host --motion fgnetfdm://127.0.0.1:45123 --washout " + chain +
      " --no-platform --duration 2.5 --motion-fade-s 0.2 "
      "--lcm-url memq:// --csv " +
      dir / "host.csv" + " > " + dir / "host.json" + " 2> " + dir / "host.err &\nH=$!\n" + WaitBound() + "python3 " +
      Sender() + " 45123 3.5 1.0 1.6\nwait $H\n$BIN cue --motion " + dir / "host.csv" + " --washout " + chain +
      " --specific-force total --no-actuator --no-figures --out " + dir / "cue" + " > /dev/null\n";
  ASSERT_EQ(RunInNetns(script, dir / "run.sh"), 0) << Slurp(dir / "host.err");
  const Csv h = ReadCsv(dir / "host.csv"), c = ReadCsv(dir / "cue" + "/cue.csv");
  ASSERT_EQ(h.names, c.names);
  ASSERT_EQ(h.rows.size(), 250u);
  ASSERT_EQ(c.rows.size(), h.rows.size());
  for (const char* col : {"x", "y", "z", "roll", "pitch", "yaw", "l1", "l2", "l3", "l4", "l5", "l6", "limited",
                          "f_x_sim", "q_sim", "fx_perc", "p_sim_perc"}) {
    const int j = h.Col(col);
    ASSERT_GE(j, 0) << col;
    for (size_t k = 0; k < h.rows.size(); ++k) ASSERT_EQ(h.rows[k][j], c.rows[k][j]) << col << " row " << k;
  }
  // The gap is in the run: the motion reached neutral (level flight, total
  // convention) exactly, and left it again.
  const int fx = h.Col("fx"), fz = h.Col("fz"), q = h.Col("q");
  size_t neutral = 0, first_neutral = 0, last_neutral = 0;
  for (size_t k = 0; k < h.rows.size(); ++k)
    if (std::stod(h.rows[k][fx]) == 0.0 && std::stod(h.rows[k][fz]) == -kG && std::stod(h.rows[k][q]) == 0.0) {
      if (neutral++ == 0) first_neutral = k;
      last_neutral = k;
    }
  EXPECT_GT(neutral, 10u);
  EXPECT_GT(first_neutral, 50u);
  EXPECT_LT(last_neutral, 240u);
  EXPECT_NE(Slurp(dir / "host.err").find("accepted"), std::string::npos);
}

// With the platform on: engage, fly, park; the final check passed on every
// setpoint (a failure is a fault, exit 3), and the legs stayed in stroke.
TEST(HostMotion, PlatformOnFliesAndParks) {
  ScratchDir dir("host_motion_platform");
  const std::string script = "$BIN host --motion fgnetfdm://127.0.0.1:45123 --duration 2 --lcm-url memq:// --csv " +
                             dir / "host.csv" + " > " + dir / "host.json" + " 2> " + dir / "host.err &\nH=$!\n" +
                             WaitBound() + "python3 " + Sender() +
                             " 45123 12 &\nS=$!\nwait $H; rc=$?\nkill $S 2>/dev/null\nexit $rc\n";
  ASSERT_EQ(RunInNetns(script, dir / "run.sh"), 0) << Slurp(dir / "host.err");
  const Csv h = ReadCsv(dir / "host.csv");
  ASSERT_EQ(h.rows.size(), 200u);
  const std::string json = Slurp(dir / "host.json");
  EXPECT_NE(json.find("\"state\": \"parked\""), std::string::npos) << json;
  double moved = 0.0;
  for (const auto& r : h.rows) moved = std::max(moved, std::abs(std::stod(r[h.Col("pitch")])));
  EXPECT_GT(moved, 0.01);  // deg: the motion reached the platform
}

TEST(HostMotion, LostStreamFaultsMotionLost) {
  ScratchDir dir("host_motion_lost");
  const std::string script =
      "$BIN host --motion fgnetfdm://127.0.0.1:45123 --no-platform --duration 20 --motion-fade-s 0.2 "
      "--motion-loss-s 0.5 --lcm-url memq:// > " +
      dir / "host.json" + " 2> " + dir / "host.err &\nH=$!\n" + WaitBound() + "python3 " + Sender() +
      " 45123 1.0\nwait $H\n";
  EXPECT_EQ(RunInNetns(script, dir / "run.sh"), 3) << Slurp(dir / "host.err");
  EXPECT_NE(Slurp(dir / "host.err").find("FAULT 12 (motion_lost)"), std::string::npos) << Slurp(dir / "host.err");
}

TEST(HostMotion, UnknownPacketVersionIsOneLine) {
  ScratchDir dir("host_motion_version");
  const std::string script =
      "$BIN host --motion fgnetfdm://127.0.0.1:45123 --no-platform --duration 5 --lcm-url memq:// --csv " +
      dir / "host.csv" + " > /dev/null 2> " + dir / "host.err &\nH=$!\n" + WaitBound() + "python3 " + Sender() +
      " 45123 1.0 9 9 23 &\nwait $H\n";
  EXPECT_EQ(RunInNetns(script, dir / "run.sh"), 1);
  const std::string err = Slurp(dir / "host.err");
  EXPECT_NE(err.find("packet version 23 is not FGNetFDM version 24 or 25"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(dir / "host.csv").good());  // no partial output
}

TEST(HostMotion, PortInUseIsOneLine) {
  ScratchDir dir("host_motion_bind");
  const std::string script =
      "python3 -c 'import socket,time; s=socket.socket(socket.AF_INET,socket.SOCK_DGRAM); "
      "s.bind((\"127.0.0.1\",45123)); time.sleep(5)' &\nP=$!\n" +
      WaitBound() + "$BIN host --motion fgnetfdm://127.0.0.1:45123 --duration 1 --lcm-url memq:// 2> " +
      dir / "host.err" + "\nrc=$?\nkill $P\nexit $rc\n";
  EXPECT_EQ(RunInNetns(script, dir / "run.sh"), 1);
  const std::string err = Slurp(dir / "host.err");
  EXPECT_NE(err.find("--motion fgnetfdm://127.0.0.1:45123: cannot bind 127.0.0.1:45123: Address already in use"),
            std::string::npos)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

// --motion dds: the host binary reads AircraftMotion from a Fast DDS writer in
// this test (both on UDPv4 127.0.0.1 in a private network namespace, a
// domain of this test's own). Sample k carries values that name k, so each
// CSV row is checked against the sample it must be: the motion as the chain
// used it is a written sample, exactly, the samples in order; non-finite,
// out-of-range and out-of-order samples (one of each every 50 samples, so
// some arrive however late discovery completes) are rejected, counted alike
// in the summary line, and never used.
TEST(HostMotion, DdsSourceFliesTheWrittenSamples) {
  ASSERT_NE(getenv("SKIP_DEFAULT_XML_FILE"), nullptr) << "run with SKIP_DEFAULT_XML_FILE=1";
  ScratchDir dir("host_motion_dds");
  ASSERT_TRUE(EnterPrivateNetns());  // the host started below inherits it
  auto fx_of = [](int64_t k) { return 1e-3 * static_cast<double>(k); };
  auto fz_of = [](int64_t k) { return -kG + 1e-4 * static_cast<double>(k); };
  auto q_of = [](int64_t k) { return -2e-4 * static_cast<double>(k); };
  // Phases within each 50 samples of the bad ones.
  constexpr int64_t kNonFinite = 10, kOutOfRange = 20, kOutOfOrder = 30;
  const std::string script =
      "$BIN host --motion dds --dds-domain 47 --dds-loopback --no-platform --duration 1.5 "
      "--motion-timeout-ms 2000 --lcm-url memq:// --log " +
      dir / "host.lcm" + " --csv " + dir / "host.csv" + " > " + dir / "host.json" + " 2> " + dir / "host.err\n";
  std::atomic<int> rc{-100};
  std::thread host([&] { rc = RunLocal(script, dir / "run.sh"); });
  {
    transport::DdsMotionWriter w(transport::DdsMotionOptions{47, true});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (w.matched() == 0 && rc == -100 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the reader's side of discovery
    for (int64_t k = 0; rc == -100 && std::chrono::steady_clock::now() < deadline; ++k) {
      transport::AircraftMotionMsg m;
      m.seq = k;
      m.t = 0.01 * static_cast<double>(k);
      m.f[0] = fx_of(k), m.f[2] = fz_of(k);
      m.omega[1] = q_of(k);
      if (k % 50 == kNonFinite) m.f[1] = std::nan("");
      if (k % 50 == kOutOfRange) m.omega[0] = 25.0;  // rad/s, beyond 20
      w.Publish(m);
      if (k % 50 == kOutOfOrder) {  // a repeat of an older sample after it
        m.seq = k - 5, m.t = 0.01 * static_cast<double>(k - 5), m.f[0] = 7.0;
        w.Publish(m);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  host.join();
  const std::string err = Slurp(dir / "host.err");
  ASSERT_EQ(rc, 0) << err;
  long long nonfinite = -1, range = -1, order = -1;
  const auto at = err.find("rejected: non-finite ");
  ASSERT_NE(at, std::string::npos) << err;
  ASSERT_EQ(std::sscanf(err.c_str() + at, "rejected: non-finite %lld, out of range %lld, out of order %lld", &nonfinite,
                        &range, &order),
            3)
      << err;
  EXPECT_GE(nonfinite, 2) << err;  // the run spans 150 samples: at least 2 of each
  EXPECT_LE(std::abs(nonfinite - range), 1) << err;
  EXPECT_LE(std::abs(range - order), 1) << err;
  const Csv h = ReadCsv(dir / "host.csv");
  ASSERT_EQ(h.rows.size(), 150u);
  const int fx = h.Col("fx"), fy = h.Col("fy"), fz = h.Col("fz"), p = h.Col("p"), q = h.Col("q"), r = h.Col("r");
  ASSERT_GE(std::min({fx, fy, fz, p, q, r}), 0);
  int64_t last = -1, distinct = 0;
  for (size_t i = 0; i < h.rows.size(); ++i) {
    const auto& row = h.rows[i];
    const int64_t k = std::llround(std::stod(row[fx]) / 1e-3);
    ASSERT_EQ(std::stod(row[fx]), fx_of(k)) << "row " << i;
    ASSERT_EQ(std::stod(row[fz]), fz_of(k)) << "row " << i;
    ASSERT_EQ(std::stod(row[q]), q_of(k)) << "row " << i;
    ASSERT_EQ(std::stod(row[fy]), 0.0) << "row " << i;
    ASSERT_EQ(std::stod(row[p]), 0.0) << "row " << i;
    ASSERT_EQ(std::stod(row[r]), 0.0) << "row " << i;
    ASSERT_GE(k, last) << "row " << i << ": samples out of order";
    ASSERT_NE(k % 50, kNonFinite) << "row " << i << ": a non-finite sample was used";
    ASSERT_NE(k % 50, kOutOfRange) << "row " << i << ": an out-of-range sample was used";
    if (k != last) ++distinct;
    last = k;
  }
  EXPECT_GT(distinct, 50);  // mostly a new sample a tick (100 Hz both sides)

  // The LCM log: the motion in (CYBERCUE_MOTION) and the simulator pilot's
  // motion out (CYBERCUE_MOTION_SIM), one message per run tick, equal to the
  // CSV's fx..r and f_x_sim..r_sim (the CSV's rates in deg/s: the logged rad/s
  // times kRadToDeg, the CSV's own conversion) to the last printed digit.
  std::vector<transport::AircraftMotionMsg> in;
  std::vector<transport::SimulatorMotionMsg> out;
  for (const auto& e : transport::ReadLcmLog(dir / "host.lcm")) {
    const int n = static_cast<int>(e.data.size());
    if (e.channel == transport::kMotionChannel) {
      ASSERT_TRUE(transport::Decode(e.data.data(), n, &in.emplace_back()));
    } else if (e.channel == transport::kMotionSimChannel) {
      ASSERT_TRUE(transport::Decode(e.data.data(), n, &out.emplace_back()));
    }
  }
  ASSERT_EQ(in.size(), h.rows.size());
  ASSERT_EQ(out.size(), h.rows.size());
  const char* in_cols[6] = {"fx", "fy", "fz", "p", "q", "r"};
  const char* sim_cols[6] = {"f_x_sim", "f_y_sim", "f_z_sim", "p_sim", "q_sim", "r_sim"};
  double moved = 0.0;
  for (size_t k = 0; k < h.rows.size(); ++k) {
    const double t = std::stod(h.rows[k][h.Col("t")]);
    ASSERT_EQ(in[k].seq, static_cast<int64_t>(k));
    ASSERT_EQ(out[k].seq, static_cast<int64_t>(k));
    ASSERT_EQ(in[k].t, t) << k;
    ASSERT_EQ(out[k].t, t) << k;
    for (int i = 0; i < 6; ++i) {
      const double logged_in = i < 3 ? in[k].f[i] : in[k].omega[i - 3];
      const double logged_sim = i < 3 ? out[k].f[i] : out[k].omega[i - 3] * kRadToDeg;
      ASSERT_EQ(logged_in, std::stod(h.rows[k][h.Col(in_cols[i])])) << in_cols[i] << " row " << k;
      ASSERT_EQ(logged_sim, std::stod(h.rows[k][h.Col(sim_cols[i])])) << sim_cols[i] << " row " << k;
      moved = std::max(moved, std::abs(logged_sim));
    }
  }
  EXPECT_GT(moved, 1e-4);  // the platform's cue is not all zeros
}

}  // namespace
}  // namespace cybercue::testing
