// `cybercue cue` on 10 minutes of motion at 100 Hz (60 001 ticks) through the
// classical chain, limiter, IK, actuator model, FK, simulator cue and the
// perception models, on the shipped platform. Target: <= 1 s for the whole
// process on one core with --no-figures.
//   taskset -c 1 ./build/bin/cue_bench --benchmark_repetitions=3
// BM_CueProcess runs the cybercue executable beside this one (fork + exec +
// reading, computing and writing the files); BM_CueInProcess is the same
// work through the C++ API, split into its parts by BM_CueChainOnly.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/io/csv.h"
#include "cybercue/units.h"

namespace {

using namespace cybercue;
namespace fs = std::filesystem;

// A 10-minute manoeuvring flight (sums of sines, accelerometer convention),
// written once with shortest round-trip decimals.
std::string MotionFile() {
  // One file, reused by later runs (the motion is deterministic).
  const std::string path = "/tmp/cybercue_cue_bench_motion.csv";
  if (fs::exists(path)) return path;
  std::string s = "# specific_force: total\nt,fx,fy,fz,p,q,r\n";
  char buf[64];
  for (int k = 0; k <= 60000; ++k) {
    const double t = k / 100.0;
    const double v[7] = {t,
                         0.8 * std::sin(0.31 * t) + 0.3 * std::sin(1.7 * t + 1),
                         0.5 * std::sin(0.53 * t + 2) + 0.2 * std::sin(2.9 * t),
                         -kGravity + 0.7 * std::sin(0.41 * t + 0.3) + 0.2 * std::sin(3.3 * t),
                         0.10 * std::sin(0.23 * t) + 0.04 * std::sin(1.9 * t + 1),
                         0.06 * std::sin(0.37 * t + 1) + 0.02 * std::sin(2.3 * t),
                         0.05 * std::sin(0.19 * t + 2)};
    for (int c = 0; c < 7; ++c) {
      if (c) s += ',';
      s.append(buf, static_cast<size_t>(io::FormatDouble(buf, sizeof buf, v[c])));
    }
    s += '\n';
  }
  io::WriteTextFile(path, s);
  return path;
}

std::string Self() { return fs::read_symlink("/proc/self/exe").parent_path().string(); }

void BM_CueProcess(benchmark::State& state) {
  const std::string motion = MotionFile();
  const std::string out = "/tmp/cybercue_cue_bench_out_" + std::to_string(::getpid());
  const std::string cmd = Self() + "/cybercue cue --motion " + motion + " --washout " + CYBERCUE_CONFIG_DIR +
                          "/washout/classical.yaml --no-figures --out " + out + " > /dev/null";
  for (auto _ : state)
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("cybercue cue failed");
  fs::remove_all(out);
}
// Wall time of the child process (CPU time is the child's, not measured here).
BENCHMARK(BM_CueProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_CueInProcess(benchmark::State& state) {
  const std::string motion = MotionFile();
  const std::string dir = CYBERCUE_CONFIG_DIR;
  const std::string out = "/tmp/cybercue_cue_bench_api_" + std::to_string(::getpid());
  for (auto _ : state) {
    const auto chain = config::LoadChainSpec(dir + "/washout/classical.yaml");
    const auto platform = config::LoadPlatformConfig(dir + "/platform/simona.yaml");
    const auto res = cueing::Cue(cueing::ReadMotionCsv(motion), chain, platform);
    cueing::WriteCueFiles(res, out);
    benchmark::DoNotOptimize(res.ticks);
  }
  fs::remove_all(out);
}
BENCHMARK(BM_CueInProcess)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The chain alone (motion already in memory, nothing written).
void BM_CueChainOnly(benchmark::State& state) {
  const std::string dir = CYBERCUE_CONFIG_DIR;
  const auto motion = cueing::ReadMotionCsv(MotionFile());
  const auto chain = config::LoadChainSpec(dir + "/washout/classical.yaml");
  const auto platform = config::LoadPlatformConfig(dir + "/platform/simona.yaml");
  cueing::CueOptions opt;
  opt.perception = cueing::LoadPerceptionFile(cueing::DefaultPerceptionFile());
  opt.actuator = state.range(0) != 0;
  for (auto _ : state) {
    const auto res = cueing::Cue(motion, chain, platform, opt);
    benchmark::DoNotOptimize(res.ticks);
  }
}
BENCHMARK(BM_CueChainOnly)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
