// Platform and washout timing: IK per pose, FK from a nearby pose, and one
// full tick of 6-DOF classical washout + limiter + IK (MotionSystem::Step).
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/washout/chain.h"

namespace {

using namespace cybercue;

const platform::PlatformConfig& Simona() {
  static const auto cfg = config::LoadPlatformConfig(std::string(CYBERCUE_CONFIG_DIR) + "/platform/simona.yaml");
  return cfg;
}

std::vector<platform::Pose> Poses(int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<platform::Pose> v(static_cast<size_t>(n));
  for (auto& q : v) q << 0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng), 0.25 * u(rng), 0.25 * u(rng), 0.25 * u(rng);
  for (auto& q : v) q *= scale;
  return v;
}

void BM_InverseKinematics(benchmark::State& state) {
  const platform::StewartPlatform sp(Simona().geometry);
  const auto poses = Poses(1024, 1);
  size_t i = 0;
  for (auto _ : state) {
    auto l = sp.InverseKinematics(poses[i++ & 1023]);
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ForwardKinematicsNearby(benchmark::State& state) {
  // The previous tick's pose as the guess: a platform moving at 1 m/s and
  // 1 rad/s is at most ~1 cm / 0.01 rad away at 100 Hz.
  const platform::StewartPlatform sp(Simona().geometry);
  const auto poses = Poses(1024, 2);
  const auto steps = Poses(1024, 3, 0.04);
  std::vector<platform::Legs> legs;
  for (size_t k = 0; k < 1024; ++k) legs.push_back(sp.InverseKinematics(poses[k]));
  size_t i = 0;
  int64_t failures = 0, iterations = 0;
  for (auto _ : state) {
    const size_t k = i++ & 1023;
    auto r = sp.ForwardKinematics(legs[k], poses[k] + steps[k]);
    failures += !r.ok();
    iterations += r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["newton_iters"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ForwardKinematicsNearby);

// One MotionSystem tick with the classical 6-DOF chain. arg 0: gentle motion
// (limiter idle); arg 1: violent motion (limiter active on most ticks).
void BM_MotionSystemStep(benchmark::State& state) {
  platform::MotionSystem ms(config::LoadChainSpec(std::string(CYBERCUE_CONFIG_DIR) + "/washout/classical.yaml"),
                            Simona(), 0.01);
  const double a = state.range(0) ? 30.0 : 0.5;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<washout::AircraftMotion> in(4096);
  for (size_t k = 0; k < in.size(); ++k) {
    const double t = 0.01 * static_cast<double>(k);
    auto& m = in[k];
    m.fx = a * std::sin(0.7 * t);
    m.fy = a * std::sin(1.1 * t + 1);
    m.fz = a * std::sin(0.9 * t + 2);
    m.p = 0.1 * a * std::sin(1.3 * t);
    m.q = 0.1 * a * std::sin(0.8 * t + 0.5);
    m.r = 0.1 * a * std::sin(0.6 * t + 0.2);
    if (state.range(0)) m.fx += 10 * u(rng);
  }
  size_t i = 0;
  int64_t limited = 0;
  for (auto _ : state) {
    const auto& out = ms.Step(in[i++ & 4095]);
    limited += out.limited;
    benchmark::DoNotOptimize(out.legs);
  }
  state.counters["limited_frac"] = benchmark::Counter(static_cast<double>(limited), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MotionSystemStep)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
