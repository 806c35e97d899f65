// Per-tick time of the MPC cueing chain (config/washout/mpc.yaml) plus the
// platform's setpoint limiter and IK, on one core: p50, p99 and max over a
// run of ticks, in wall time and in the thread's CPU time (us; on a shared
// core the wall time includes the ticks spent preempted, the CPU time does
// not), and the mean CPU time per tick. Target: p99 <= 2 ms on one core.
//   taskset -c 1 build/bin/mpc_bench
// Cases:
// - the motion set the MPC is meant to cue (docs/cueing-mpc.md), the
//   recordings under config/tune/, fed as `cue` feeds them (specific force
//   minus level 1 g, angular accelerations by central differences): the
//   seed's roll task, bank-to-bank, surge steps, a JSBSim c172 flight;
// - stress cases: violent steps on all six axes (the constraints bind, the QP
//   works hardest) and a gentle multisine (the constraints idle).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/platform/limiter.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/washout/chain.h"

namespace {

using namespace cybercue;

washout::AircraftMotion Synthetic(int k, bool violent) {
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

// A synthetic case's 6000 ticks (60 s).
std::vector<washout::AircraftMotion> SyntheticMotion(bool violent) {
  std::vector<washout::AircraftMotion> v(6000);
  for (int k = 0; k < 6000; ++k) v[static_cast<size_t>(k)] = Synthetic(k, violent);
  return v;
}

// A recorded motion file (at its own rate, 100 Hz for the motion set): fz
// minus level 1 g, central-difference angular accelerations, the attitude
// when given. `incremental` for files that do not declare their convention.
std::vector<washout::AircraftMotion> RecordedMotion(const std::string& file) {
  const cueing::MotionSeries mo = cueing::ReadMotionCsv(file);
  const double g_off = mo.declared == cueing::SpecificForce::kTotal ? kGravity : 0.0;
  const size_t n = mo.t.size();
  const double dt = (mo.t.back() - mo.t.front()) / static_cast<double>(n - 1);
  auto diff = [&](const std::vector<double>& x, size_t k) {
    const size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, n - 1);
    return (x[b] - x[a]) / (static_cast<double>(b - a) * dt);
  };
  std::vector<washout::AircraftMotion> v(n);
  for (size_t k = 0; k < n; ++k) {
    auto& m = v[k];
    m.fx = mo.fx[k], m.fy = mo.fy[k], m.fz = mo.fz[k] + g_off;
    m.p = mo.p[k], m.q = mo.q[k], m.r = mo.r[k];
    m.p_dot = diff(mo.p, k), m.q_dot = diff(mo.q, k), m.r_dot = diff(mo.r, k);
    if (!mo.phi.empty()) m.phi = mo.phi[k], m.theta = mo.theta[k], m.psi = mo.psi[k];
  }
  return v;
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_MpcTick(benchmark::State& state, const std::vector<washout::AircraftMotion>& motion) {
  const std::string cfg = CYBERCUE_CONFIG_DIR;
  washout::WashoutChain chain(config::LoadChainSpec(cfg + "/washout/mpc.yaml"), 0.01);
  const auto pc = config::LoadPlatformConfig(cfg + "/platform/simona.yaml");
  const platform::StewartPlatform sp(pc.geometry);
  platform::SetpointLimiter lim(sp, pc.limiter, 0.01);
  const size_t ticks = motion.size();
  std::vector<double> us(ticks), cpu_us(ticks);
  std::vector<double> all, all_cpu;
  all.reserve(ticks);
  all_cpu.reserve(ticks);
  long limited = 0;
  double cpu = 0.0;
  for (auto _ : state) {
    chain.Reset();
    lim.Reset(washout::Pose::Zero());
    const double c0 = ThreadCpuSeconds();
    for (size_t k = 0; k < ticks; ++k) {
      const double k0 = ThreadCpuSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      const washout::Pose q = chain.Step(motion[k]);
      const auto& out = lim.Step(q);
      const auto t1 = std::chrono::steady_clock::now();
      cpu_us[k] = 1e6 * (ThreadCpuSeconds() - k0);
      benchmark::DoNotOptimize(out);
      limited += out.limited ? 1 : 0;
      us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
    cpu += ThreadCpuSeconds() - c0;
    all.insert(all.end(), us.begin(), us.end());
    all_cpu.insert(all_cpu.end(), cpu_us.begin(), cpu_us.end());
  }
  std::sort(all.begin(), all.end());
  std::sort(all_cpu.begin(), all_cpu.end());
  auto pct = [](const std::vector<double>& v, double p) {
    return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
  };
  state.counters["ticks"] = static_cast<double>(all.size());
  state.counters["p50_us"] = pct(all, 0.5);
  state.counters["p99_us"] = pct(all, 0.99);
  state.counters["max_us"] = all.back();
  state.counters["cpu_p99_us"] = pct(all_cpu, 0.99);
  state.counters["cpu_max_us"] = all_cpu.back();
  state.counters["cpu_us_per_tick"] = 1e6 * cpu / static_cast<double>(all.size());
  state.counters["limited_ticks"] = static_cast<double>(limited);
  const auto* p = mpc::PlannerOf(chain);
  state.counters["fallbacks"] = static_cast<double>(p->counters().fallbacks);
  state.counters["max_iter"] = static_cast<double>(p->counters().max_iterations);
  state.counters["qp_vars"] = p->variables();
  state.counters["qp_rows"] = p->constraints();
}

// The cases, built before main() runs the benchmarks (the recordings read once).
const int kRegistered = [] {
  mpc::RegisterMpcChainType();
  const std::string tune = std::string(CYBERCUE_CONFIG_DIR) + "/tune/";
  struct Case {
    const char* name;
    std::vector<washout::AircraftMotion> motion;
  };
  static std::vector<Case> cases;
  cases.push_back({"roll_task", RecordedMotion(tune + "roll-task.csv")});
  cases.push_back({"bank_to_bank", RecordedMotion(tune + "bank-to-bank.csv")});
  cases.push_back({"surge_steps", RecordedMotion(tune + "surge-steps.csv")});
  cases.push_back({"jsbsim_c172", RecordedMotion(tune + "jsbsim-c172-manoeuvres.csv")});
  cases.push_back({"stress_gentle", SyntheticMotion(false)});
  cases.push_back({"stress_violent", SyntheticMotion(true)});
  for (const auto& c : cases)
    benchmark::RegisterBenchmark((std::string("BM_MpcTick/") + c.name).c_str(), BM_MpcTick, c.motion)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  return static_cast<int>(cases.size());
}();

}  // namespace

BENCHMARK_MAIN();
