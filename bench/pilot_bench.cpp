// Simulated pilot timing: one Next() (both delayed channels + remnant) and a
// full 90 s closed loop (RunOffline with the shipped pilot, no CSV output).
#include <benchmark/benchmark.h>

#include <string>

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace {

using namespace cybercue;

config::TaskConfig Config() { return config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml"); }

void BM_PilotNext(benchmark::State& state) {
  const auto cfg = Config();
  const auto cond = config::ResolveCondition(cfg, "one-to-one");
  const auto p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  pilot::SimulatedPilot pilot(p, cfg.task.dt, 1, /*remnant_on=*/true);
  task::Observation obs;
  int64_t k = 0;
  for (auto _ : state) {
    obs.k = k;
    obs.e = 1e-3 * static_cast<double>(k & 1023);
    obs.phi_w = -obs.e;
    benchmark::DoNotOptimize(pilot.Next(obs));
    ++k;
  }
}
BENCHMARK(BM_PilotNext);

void BM_Simulate90s(benchmark::State& state) {
  auto cfg = Config();
  const auto kinds = {aircraft::IntegratorKind::kExact, aircraft::IntegratorKind::kArkode,
                      aircraft::IntegratorKind::kCvode};
  cfg.task.integrator.kind = *(kinds.begin() + state.range(0));
  const auto cond = config::ResolveCondition(cfg, "one-to-one");
  const auto p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  task::RollTrackingTask task(cfg.task, cond, config::DefaultMotionSetup());
  pilot::SimulatedPilot pilot(p, cfg.task.dt, 1, true);
  for (auto _ : state) {
    auto rows = task::RunOffline(task, pilot, cfg.task.ticks());
    benchmark::DoNotOptimize(rows.data());
  }
  state.SetLabel(state.range(0) == 0 ? "exact" : state.range(0) == 1 ? "arkode" : "cvode");
}
BENCHMARK(BM_Simulate90s)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_AnalyzeLoop(benchmark::State& state) {
  const auto cfg = Config();
  const auto cond = config::ResolveCondition(cfg, "k1-w0.5");
  const auto p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  const auto hc = signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain);
  for (auto _ : state) benchmark::DoNotOptimize(pilot::AnalyzeLoop(p, hc, cond));
}
BENCHMARK(BM_AnalyzeLoop)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
