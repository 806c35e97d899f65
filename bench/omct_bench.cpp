// The OMCT of the complete chain (cueing/omct.h): the shipped 10 tests x 12
// frequencies (config/omct/icao-9625.yaml) on the classical chain and the
// shipped platform, actuator model on. Target: <= 2 s on one core
// (the runner is single-threaded).
//   ./build/bin/omct_bench --benchmark_min_time=1x
#include <string>

#include <benchmark/benchmark.h>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/chain.h"

namespace {

using namespace cybercue;

void BM_OmctFull(benchmark::State& state) {
  const std::string dir = CYBERCUE_CONFIG_DIR;
  const auto def = cueing::LoadOmctDefinition(dir + "/omct/icao-9625.yaml");
  const auto chain = config::LoadChainSpec(dir + "/washout/classical.yaml");
  const auto platform = config::LoadPlatformConfig(dir + "/platform/simona.yaml");
  const bool actuator = state.range(0) != 0;
  size_t points = 0;
  for (auto _ : state) {
    const auto out = cueing::RunOmct(def, chain, platform, actuator);
    points = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_OmctFull)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
