// The real peer: JSBSim (PyPI jsbsim 1.3.3, in the test venv) flies the
// c172x elevator-doublet script headless in real time and streams FGNetFDM
// through its own FLIGHTGEAR output to `cybercue host --motion fgnetfdm://`
// over loopback, in a private network namespace (the host binds first).
// Checked against JSBSim's Python API for the same run
// (tests/host/data/jsbsim_fgnetfdm.py records every frame): every run tick's
// motion equals one of JSBSim's frames within float32 precision (the packet
// carries float32), in order; the level-flight specific force is an
// accelerometer's (fz ~ -g); the platform engages, flies and parks with every
// setpoint through the final check (exit 0); and the recorded flight, cued
// offline by `cybercue cue` on the frames the host used, gives the host's cue.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "host_test_util.h"

namespace cybercue::testing {
namespace {

constexpr double kTolF32 = 2.4e-7;    // relative: two float32 roundings
constexpr double kTolRateAbs = 1e-7;  // rad/s: float32 angles and Euler rates -> body rates
constexpr double kTolPoseDeg = 1e-5;  // deg, m: the pose from float32 inputs against double ones

std::vector<std::vector<double>> ReadNumbers(const std::string& path, std::vector<std::string>* names) {
  std::ifstream f(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  bool header = false;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string x;
    std::vector<std::string> cells;
    while (std::getline(ss, x, ',')) cells.push_back(x);
    if (!header) {
      *names = cells;
      header = true;
      continue;
    }
    std::vector<double> v;
    for (const auto& c : cells) v.push_back(std::stod(c));
    rows.push_back(v);
  }
  return rows;
}
int Col(const std::vector<std::string>& n, const std::string& c) {
  return static_cast<int>(std::find(n.begin(), n.end(), c) - n.begin());
}

TEST(HostJsbsim, DecodedMotionEqualsJsbsimsAndOfflineCueEqualsLive) {
  const std::string py = PeerPython();
  ASSERT_FALSE(py.empty());
  ScratchDir dir("host_jsbsim");
  const std::string data = std::string(CYBERCUE_CONFIG_DIR) + "/../tests/host/data/";
  // JSBSim resolves its output address with getaddrinfo(AI_ADDRCONFIG),
  // which finds no IPv4 address in a namespace whose only address is
  // 127.0.0.1: a second address on the private loopback lets it resolve
  // 127.0.0.1 (traffic stays on lo).
  const std::string script =
      "ip addr add 10.255.0.1/32 dev lo\n$BIN host --motion fgnetfdm://127.0.0.1:45123 --duration 6 --lcm-url memq:// "
      "--csv " +
      dir / "host.csv" + " > " + dir / "host.json" + " 2> " + dir / "host.err &\nH=$!\n" +
      "for i in $(seq 1 200); do grep -q ':B043 ' /proc/net/udp && break; sleep 0.05; done\n" + py + " " + data +
      "jsbsim_fgnetfdm.py 45123 13 " + dir / "jsb.csv" + " > " + dir / "jsb.log" + " 2>&1\nwait $H\n";
  ASSERT_EQ(RunInNetns(script, dir / "run.sh"), 0) << Slurp(dir / "host.err") << Slurp(dir / "jsb.log");
  EXPECT_NE(Slurp(dir / "host.json").find("\"state\": \"parked\""), std::string::npos);

  std::vector<std::string> hn, jn;
  const auto h = ReadNumbers(dir / "host.csv", &hn);
  const auto j = ReadNumbers(dir / "jsb.csv", &jn);
  ASSERT_EQ(h.size(), 600u);
  ASSERT_GT(j.size(), 1200u);
  const char* ax[] = {"fx", "fy", "fz", "p", "q", "r"};
  auto matches = [&](const std::vector<double>& hr, const std::vector<double>& jr) {
    for (int i = 0; i < 6; ++i) {
      const double a = hr[static_cast<size_t>(Col(hn, ax[i]))], b = jr[static_cast<size_t>(Col(jn, ax[i]))];
      const double tol = i < 3 ? kTolF32 * std::abs(b) + 1e-9 : kTolF32 * std::abs(b) + kTolRateAbs;
      if (!(std::abs(a - b) <= tol)) return false;
    }
    return true;
  };
  // Each run tick's motion is one of JSBSim's frames, the frames in order.
  std::vector<size_t> used;
  size_t from = 0;
  for (size_t k = 0; k < h.size(); ++k) {
    size_t found = j.size();
    for (size_t m = from; m < (k == 0 ? j.size() : std::min(j.size(), from + 20)); ++m)
      if (matches(h[k], j[m])) {
        found = m;
        break;
      }
    ASSERT_LT(found, j.size()) << "run tick " << k << " matches no JSBSim frame after " << from;
    used.push_back(found);
    from = found;
  }
  // Level flight before the doublet: an accelerometer's reading.
  const double fz0 = h[0][static_cast<size_t>(Col(hn, "fz"))];
  EXPECT_NEAR(fz0, -9.8, 0.3);
  // The doublet is in the run: the pitch rate moved.
  double qmax = 0.0;
  for (const auto& r : h) qmax = std::max(qmax, std::abs(r[static_cast<size_t>(Col(hn, "q"))]));
  EXPECT_GT(qmax, 0.05);

  // The recorded flight, offline: JSBSim's own values at the frames the host
  // used, cued by `cybercue cue`, give the host's pose.
  {
    std::ofstream f(dir / "flight.csv");
    f << "# specific_force: total\nt,fx,fy,fz,p,q,r\n";
    f.precision(17);
    for (size_t k = 0; k < used.size(); ++k) {
      f << static_cast<double>(k) * 0.01;
      for (const char* c : ax) f << "," << j[used[k]][static_cast<size_t>(Col(jn, c))];
      f << "\n";
    }
  }
  ASSERT_EQ(RunLocal("$BIN cue --motion " + dir / "flight.csv" +
                         " --washout classical --no-actuator --no-figures --out " + dir / "cue" + " > /dev/null",
                     dir / "cue.sh"),
            0);
  std::vector<std::string> cn;
  const auto c = ReadNumbers(dir / "cue" + "/cue.csv", &cn);
  ASSERT_EQ(c.size(), h.size());
  double worst = 0.0;
  for (const char* col : {"x", "y", "z", "roll", "pitch", "yaw"})
    for (size_t k = 0; k < h.size(); ++k)
      worst =
          std::max(worst, std::abs(h[k][static_cast<size_t>(Col(hn, col))] - c[k][static_cast<size_t>(Col(cn, col))]));
  EXPECT_LT(worst, kTolPoseDeg);
  std::printf("jsbsim: %zu run ticks, frames %zu..%zu, pose live vs offline max |diff| %.3g (m, deg)\n", h.size(),
              used.front(), used.back(), worst);
}

}  // namespace
}  // namespace cybercue::testing
