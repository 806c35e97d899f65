// One tick and a full 90 s replay of the roll-tracking task, on each
// integrator path. Run: build/bin/task_bench --benchmark_repetitions=5
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "cybercue/config/task_config.h"
#include "cybercue/task/run_loop.h"

namespace {

using cybercue::aircraft::IntegratorKind;

cybercue::task::TaskParams Params(IntegratorKind kind) {
  auto p = cybercue::config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml").task;
  p.integrator.kind = kind;
  return p;
}

std::vector<double> Stick(long long n) {
  std::vector<double> u(static_cast<size_t>(n));
  for (long long k = 0; k < n; ++k)
    u[static_cast<size_t>(k)] = 0.01 * std::sin(0.013 * k) + 0.003 * std::sin(0.071 * k);
  return u;
}

void BM_Tick(benchmark::State& state) {
  const auto kind = static_cast<IntegratorKind>(state.range(0));
  cybercue::task::RollTrackingTask task(Params(kind), {"k1-w0.5", 1.0, 0.5}, cybercue::config::DefaultMotionSetup());
  const auto u = Stick(9000);
  long long k = 0;
  for (auto _ : state) {
    task.Step(u[static_cast<size_t>(k)]);
    benchmark::DoNotOptimize(task.observation().phi_w);
    if (++k == 9000) {
      state.PauseTiming();
      task.Reset();
      k = 0;
      state.ResumeTiming();
    }
  }
  state.SetLabel(cybercue::aircraft::ToString(kind));
}

void BM_Replay90s(benchmark::State& state) {
  const auto kind = static_cast<IntegratorKind>(state.range(0));
  const auto p = Params(kind);
  cybercue::task::RollTrackingTask task(p, {"k1-w0.5", 1.0, 0.5}, cybercue::config::DefaultMotionSetup());
  cybercue::task::RecordedStick stick(Stick(p.ticks()));
  for (auto _ : state) {
    auto rows = cybercue::task::RunOffline(task, stick, p.ticks());
    benchmark::DoNotOptimize(rows.data());
  }
  state.SetLabel(cybercue::aircraft::ToString(kind));
}

#define PATHS                                          \
  ->Arg(static_cast<int>(IntegratorKind::kExact))      \
      ->Arg(static_cast<int>(IntegratorKind::kArkode)) \
      ->Arg(static_cast<int>(IntegratorKind::kCvode))
BENCHMARK(BM_Tick) PATHS;
BENCHMARK(BM_Replay90s) PATHS->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
