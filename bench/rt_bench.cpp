// Costs of the real-time pieces the tick uses: queue push, histogram record,
// stick guard update, seqlock read, and one full host tick's task step.
#include <benchmark/benchmark.h>

#include "cybercue/config/task_config.h"
#include "cybercue/rt/latest_sample.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/spsc_queue.h"
#include "cybercue/rt/stick_guard.h"
#include "cybercue/rt/timing_stats.h"
#include "cybercue/task/roll_tracking_task.h"

namespace {
using namespace cybercue;

struct Rec {
  int64_t k;
  double x[24];
};

void BM_SpscPushPop(benchmark::State& s) {
  rt::SpscQueue<Rec> q(1024);
  Rec r{};
  for (auto _ : s) {
    q.Push(r);
    q.Pop(r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SpscPushPop);

void BM_HistogramRecord(benchmark::State& s) {
  rt::TimingStats t;
  int64_t ns = 1000;
  for (auto _ : s) {
    t.Record(ns, ns / 2, false, 0);
    ns = (ns * 7 + 13) % 5'000'000;
  }
}
BENCHMARK(BM_HistogramRecord);

void BM_StickGuardLive(benchmark::State& s) {
  rt::LatestSample slot;
  rt::LiveStick stick(slot, {});
  task::Observation obs;
  int64_t c = 0;
  for (auto _ : s) {
    ++c;
    slot.Write({c, 0, rt::MonotonicNs(), 0.1, c});
    benchmark::DoNotOptimize(stick.Next(obs));
  }
}
BENCHMARK(BM_StickGuardLive);

void BM_TaskStep(benchmark::State& s) {
  const auto cfg = config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  task::RollTrackingTask task(cfg.task, config::ResolveCondition(cfg, "k1-w0.5"), config::DefaultMotionSetup());
  int64_t k = 0;
  for (auto _ : s) {
    const auto row = task.Row(0.01);
    benchmark::DoNotOptimize(row);
    task.Step(0.01);
    if (++k == cfg.task.ticks()) {
      s.PauseTiming();
      task.Reset();
      k = 0;
      s.ResumeTiming();
    }
  }
}
BENCHMARK(BM_TaskStep);

}  // namespace

BENCHMARK_MAIN();
