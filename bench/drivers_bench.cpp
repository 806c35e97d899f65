// Platform outputs: the tick's cost of the Moog driver step and of a rig
// frame encode, and the link's real 60 Hz command stream (intervals between
// packets received on loopback). Run the stream benchmark inside a private
// network namespace:
//   scripts/netns-run.sh 'build/bench/drivers_bench'
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cybercue/config/platform_file.h"
#include "cybercue/drivers/moog_driver.h"
#include "cybercue/drivers/rig_template.h"

namespace {

using namespace cybercue;

platform::PlatformConfig Moog() {
  return config::LoadPlatformConfig(std::string(CYBERCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml");
}

// MoogDriver::Step in engaged (the run's per-tick cost).
void BM_MoogDriverStepEngaged(benchmark::State& st) {
  drivers::DriverParams p;
  p.limits = Moog().limits;
  drivers::MoogDriver d(p);
  drivers::FeedbackRecord fb;
  fb.packet.state_word = drivers::moog::kModeDof | 1;
  int64_t now = 0;
  d.Step(now, drivers::Request::kEngage, washout::Pose::Zero(), &fb);
  now += 10'000'000;
  fb.arrival_ns = now;
  d.Step(now, drivers::Request::kNone, washout::Pose::Zero(), &fb);
  fb.packet.state_word = drivers::moog::kModeDof | 3;
  washout::Pose sp = washout::Pose::Zero();
  for (auto _ : st) {
    now += 10'000'000;
    fb.arrival_ns = now;
    sp[3] = 0.3 * std::sin(1e-9 * static_cast<double>(now));
    benchmark::DoNotOptimize(d.Step(now, drivers::Request::kNone, sp, &fb));
  }
}
BENCHMARK(BM_MoogDriverStepEngaged);

void BM_RigEncode(benchmark::State& st, const char* file) {
  const auto t = drivers::LoadRigTemplate(std::string(CYBERCUE_CONFIG_DIR) + "/rigs/" + file, Moog());
  double legs[6] = {1.1, 1.2, 1.3, 1.2, 1.1, 1.25}, pose[6] = {0.01, -0.02, 0.03, 0.1, -0.1, 0.05};
  uint8_t out[256];
  for (auto _ : st) {
    benchmark::DoNotOptimize(drivers::EncodeRigFrame(t, legs, pose, out, sizeof out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(BM_RigEncode, smc3, "smc3.yaml");
BENCHMARK_CAPTURE(BM_RigEncode, flypt, "flypt-motion4sim.yaml");
BENCHMARK_CAPTURE(BM_RigEncode, esp32, "esp32-rotary-stewart.yaml");

// The link's stream for 5 s on loopback, fed by a 100 Hz loop: packets/s and
// the intervals between packets as received (mean, max, RMS deviation from 1/60 s).
void BM_MoogLinkStream60Hz(benchmark::State& st) {
  const int rx = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(10995);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(rx, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    st.SkipWithError("cannot bind 127.0.0.1:10995");
    return;
  }
  for (auto _ : st) {
    drivers::LinkParams lp;
    lp.port = 10995;
    lp.limits = Moog().limits;
    drivers::MoogLink link(lp);
    link.Start();
    std::vector<int64_t> arrivals;
    const int64_t t0 = drivers::MonotonicNs();
    int64_t next_tick = t0;
    while (drivers::MonotonicNs() - t0 < 5'000'000'000) {
      const int64_t now = drivers::MonotonicNs();
      if (now >= next_tick) {
        drivers::CommandRecord c;
        c.t_ns = now;
        c.word = static_cast<uint32_t>(drivers::moog::Command::kNewPosition);
        link.Push(c);
        next_tick += 10'000'000;
      }
      pollfd p{rx, POLLIN, 0};
      if (::poll(&p, 1, 1) > 0) {
        uint8_t buf[64];
        if (::recv(rx, buf, sizeof buf, 0) == 32) arrivals.push_back(drivers::MonotonicNs());
      }
    }
    link.Stop();
    double sum = 0, mx = 0, ss = 0;
    for (size_t i = 1; i < arrivals.size(); ++i) {
      const double d = 1e-9 * static_cast<double>(arrivals[i] - arrivals[i - 1]);
      sum += d;
      mx = std::max(mx, d);
      ss += (d - 1.0 / 60.0) * (d - 1.0 / 60.0);
    }
    const double n = static_cast<double>(arrivals.size() > 1 ? arrivals.size() - 1 : 1);
    st.counters["packets_per_s"] = static_cast<double>(arrivals.size()) / 5.0;
    st.counters["interval_mean_ms"] = 1e3 * sum / n;
    st.counters["interval_max_ms"] = 1e3 * mx;
    st.counters["interval_rms_dev_ms"] = 1e3 * std::sqrt(ss / n);
  }
  ::close(rx);
}
BENCHMARK(BM_MoogLinkStream60Hz)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
