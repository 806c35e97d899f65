// Per-tick time of the MPC cueing chain (config/washout/mpc.yaml) plus the
// platform's setpoint limiter and IK, on one core: p50, p99 and max over a
// run of ticks, as counters (us). Target: p99 <= 2 ms, max <= 5 ms on a
// quiet machine.
//   taskset -c 1 build/bench/mpc_bench --benchmark_repetitions=1
// Motion: violent steps on all six axes (the constraints bind, the QP works
// hardest) and a gentle multisine (the constraints idle).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/platform/limiter.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/washout/chain.h"

namespace {

using namespace cybercue;

washout::AircraftMotion Motion(int k, bool violent) {
  const double t = k * 0.01;
  washout::AircraftMotion m;
  if (violent) {
    const double sq = std::sin(2 * M_PI * t / 1.7) > 0 ? 1.0 : -1.0;
    m.fx = 8.0 * sq;
    m.fy = -6.0 * (std::sin(2 * M_PI * t / 1.3) > 0 ? 1.0 : -1.0);
    m.fz = 5.0 * std::sin(2 * M_PI * t / 0.9);
    m.p = sq;
    m.q = -0.8 * (std::sin(2 * M_PI * t / 2.3) > 0 ? 1.0 : -1.0);
    m.r = 0.7 * std::sin(2 * M_PI * t / 3.1);
  } else {
    m.fx = 0.5 * std::sin(0.7 * t) + 0.3 * std::sin(2.3 * t);
    m.fy = 0.4 * std::sin(1.1 * t);
    m.p = 0.1 * std::sin(1.3 * t) + 0.05 * std::sin(4.1 * t);
    m.q = 0.05 * std::sin(0.9 * t);
    m.r = 0.05 * std::sin(0.5 * t);
  }
  return m;
}

void BM_MpcTick(benchmark::State& state) {
  const bool violent = state.range(0) != 0;
  const std::string cfg = CYBERCUE_CONFIG_DIR;
  mpc::RegisterMpcChainType();
  washout::WashoutChain chain(config::LoadChainSpec(cfg + "/washout/mpc.yaml"), 0.01);
  const auto pc = config::LoadPlatformConfig(cfg + "/platform/simona.yaml");
  const platform::StewartPlatform sp(pc.geometry);
  platform::SetpointLimiter lim(sp, pc.limiter, 0.01);
  lim.Reset(washout::Pose::Zero());
  constexpr int kTicks = 6000;  // 60 s of motion per benchmark iteration
  std::vector<double> us(kTicks);
  std::vector<double> all;
  all.reserve(kTicks * 4);
  long limited = 0;
  for (auto _ : state) {
    chain.Reset();
    lim.Reset(washout::Pose::Zero());
    for (int k = 0; k < kTicks; ++k) {
      const washout::AircraftMotion m = Motion(k, violent);
      const auto t0 = std::chrono::steady_clock::now();
      const washout::Pose q = chain.Step(m);
      const auto& out = lim.Step(q);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(out);
      limited += out.limited ? 1 : 0;
      us[static_cast<size_t>(k)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
    all.insert(all.end(), us.begin(), us.end());
  }
  std::sort(all.begin(), all.end());
  auto pct = [&](double p) { return all[static_cast<size_t>(p * static_cast<double>(all.size() - 1))]; };
  state.counters["p50_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = all.back();
  state.counters["limited_ticks"] = static_cast<double>(limited);
  const auto* p = mpc::PlannerOf(chain);
  state.counters["fallbacks"] = static_cast<double>(p->counters().fallbacks);
  state.counters["max_iter"] = static_cast<double>(p->counters().max_iterations);
  state.counters["qp_vars"] = p->variables();
  state.counters["qp_rows"] = p->constraints();
}
BENCHMARK(BM_MpcTick)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
