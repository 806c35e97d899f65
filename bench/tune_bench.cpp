// `cybercue tune` on the shipped worked example (config/tune/*.yaml): the
// motion set (closed-loop runs simulated, the manoeuvre file read) and the
// whole search (every Pareto budget), on 2 worker threads. Target:
// the roll example <= 60 s on 2 cores. Arg: 0 the seed's Eq. (1) example
// (seed-roll-half-stroke.yaml), 1 the classical chain (classical-roll-half-stroke.yaml).
//   ./build/bin/tune_bench --benchmark_filter='BM_Tune/0'
#include <string>

#include <benchmark/benchmark.h>

#include "cybercue/cueing/tune.h"

namespace {

using namespace cybercue;

void BM_Tune(benchmark::State& state) {
  const std::string dir = CYBERCUE_CONFIG_DIR;
  const auto spec = cueing::LoadTuneSpec(
      dir + (state.range(0) == 0 ? "/tune/seed-roll-half-stroke.yaml" : "/tune/classical-roll-half-stroke.yaml"));
  int64_t evals = 0;
  for (auto _ : state) {
    const auto records = cueing::BuildMotionSet(spec, 2);
    const auto res = cueing::RunTune(spec, records, 2);
    evals = res.evaluations;
    benchmark::DoNotOptimize(res.best.cost);
  }
  state.counters["evaluations"] = static_cast<double>(evals);
}
BENCHMARK(BM_Tune)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
