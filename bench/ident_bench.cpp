// Identifier speed: one 7-parameter identification of 8192 window
// samples (90 s run at 100 Hz, closed loop with pilot::SimulatedPilot,
// condition k1-w0.5, noise-free (Arg 0) and with ~80 % VAF remnant (Arg 1)),
// global search included; and one model simulation over the whole run.
#include <benchmark/benchmark.h>

#include "../tests/ident/ident_test_support.h"
#include "../tests/ident/structure_test_support.h"
#include "cybercue/config/model_file.h"

namespace {
using namespace cybercue;
using namespace cybercue::ident;

const Data& BenchData(bool remnant) {
  static Data clean, noisy;
  static bool done = false;
  if (!done) {
    const auto cfg = test::Config();
    auto p = test::TruePilot("k1-w0.5");
    p.remnant.K_n = 0.0;
    Options o;
    clean = PrepareData({test::SimulateRun(cfg, "k1-w0.5", p, 0.01, 1, 1, false)}, o);
    p.remnant.K_n = test::RemnantGain80("k1-w0.5");
    noisy = PrepareData({test::SimulateRun(cfg, "k1-w0.5", p, 0.01, 1, 7, true)}, o);
    done = true;
  }
  return remnant ? noisy : clean;
}

// One identification per repetition, a new seed each (1..20): the median
// over the 20 repetitions is the identifier's speed figure (docs/performance.md).
void BM_Identify(benchmark::State& state) {
  const Data& d = BenchData(state.range(0) != 0);
  Options o;
  static uint64_t seed[2] = {1, 1};
  long evals = 0;
  for (auto _ : state) {
    o.seed = seed[state.range(0)]++;
    const Result r = Identify(d, o);
    evals = r.evaluations;
    benchmark::DoNotOptimize(r.params.K_v);
  }
  state.counters["evaluations"] = static_cast<double>(evals);
}
BENCHMARK(BM_Identify)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true);

// The same with plain white output error (no AR(1) refit).
void BM_IdentifyWhiteOe(benchmark::State& state) {
  const Data& d = BenchData(true);
  Options o;
  o.noise_ar_order = 0;
  static uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;
    const Result r = Identify(d, o);
    benchmark::DoNotOptimize(r.params.K_v);
  }
}
BENCHMARK(BM_IdentifyWhiteOe)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true);

// The shipped lag-lead structure (config/models/lead-lag.yaml: one more
// nonlinear parameter, a third-order visual filter) on the same data (a lead
// pilot: the lag goes to its lower bound), by the general evaluator.
void BM_IdentifyLeadLag(benchmark::State& state) {
  const Data& d = BenchData(true);
  Options o;
  o.structure = config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
  static uint64_t seed = 1;
  long evals = 0;
  for (auto _ : state) {
    o.seed = seed++;
    const Result r = Identify(d, o);
    evals = r.evaluations;
    benchmark::DoNotOptimize(r.params.K_v);
  }
  state.counters["evaluations"] = static_cast<double>(evals);
}
BENCHMARK(BM_IdentifyLeadLag)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true);

// The lag-lead fit where a lag is what the pilot does: a lag-lead pilot
// (K_v 4, T_L 0.3 s, T_I 2.5 s, tau_v 0.25 s) on a gain element, 90 s from
// rest, remnant ~75 % VAF (tests/ident/structure_test.cpp), window 8.08 s on.
void BM_IdentifyLeadLagOnGain(benchmark::State& state) {
  static Data d;
  static pilot::ModelStructure m;
  if (d.e.empty()) {
    m = config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
    const pilot::ModelStructure v = m.WithoutMotion();
    std::vector<double> x = v.Starts();
    const double truth[] = {4.0, 0.3, 2.5, 0.25, 10.0, 0.3};  // K_v, T_L, T_I, tau_v, omega_nm, zeta_nm
    for (size_t i = 0; i < x.size(); ++i) x[i] = truth[i];
    Options o;
    d = PrepareData({test::FlyElement(v, x, 0.006, test::Element::kGain, 1.0, 7, 90.0, 9000)}, o);
  }
  Options o;
  o.structure = m;
  static uint64_t seed = 1;
  long evals = 0;
  for (auto _ : state) {
    o.seed = seed++;
    const Result r = Identify(d, o);
    evals = r.evaluations;
    benchmark::DoNotOptimize(r.params.K_v);
  }
  state.counters["evaluations"] = static_cast<double>(evals);
}
BENCHMARK(BM_IdentifyLeadLagOnGain)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true);

// The seed's structure by the general evaluator (fig4.yaml, general_evaluator):
// the general evaluator's own overhead.
void BM_IdentifyGeneralFig4(benchmark::State& state) {
  const Data& d = BenchData(true);
  Options o;
  o.structure = config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/fig4.yaml");
  o.general_evaluator = true;
  static uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;
    const Result r = Identify(d, o);
    benchmark::DoNotOptimize(r.params.K_v);
  }
}
BENCHMARK(BM_IdentifyGeneralFig4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true);

void BM_ModelSimulation(benchmark::State& state) {
  const Data& d = BenchData(false);
  const auto p = test::TruePilot("k1-w0.5");
  for (auto _ : state) {
    const auto y = SimulateModel(d, p);
    benchmark::DoNotOptimize(y.total.data());
  }
}
BENCHMARK(BM_ModelSimulation)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
