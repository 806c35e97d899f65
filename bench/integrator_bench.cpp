// Accuracy and cost of the SUNDIALS integrators against the exact path, for
// choosing the default (docs/performance.md, "Why ARKODE order 5").
// Run: build/bin/integrator_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Each case integrates 9000 ticks of the seed's aircraft with a stick that has
// steps; counter rel_err = max|phi - phi_exact| / max|phi_exact|.
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "cybercue/aircraft/aircraft_model.h"
#include "cybercue/config/task_config.h"

namespace {

using cybercue::aircraft::AircraftModel;
using cybercue::aircraft::IntegratorKind;

cybercue::task::TaskParams Base() {
  return cybercue::config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml").task;
}

double Stick(int k) { return 0.02 * std::sin(0.013 * k) + ((k / 250) % 2 ? 0.005 : -0.005); }

std::vector<double> Run(const cybercue::aircraft::IntegratorParams& ip) {
  auto t = Base();
  t.integrator = ip;
  AircraftModel m(t.AircraftParamsFor());
  std::vector<double> phi(9000);
  for (int k = 0; k < 9000; ++k) {
    phi[static_cast<size_t>(k)] = m.roll();
    m.Step(Stick(k));
  }
  return phi;
}

void BM_Integrator(benchmark::State& state) {
  const auto kind = static_cast<IntegratorKind>(state.range(0));
  const int order = static_cast<int>(state.range(1));
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(2)));
  const cybercue::aircraft::IntegratorParams ip{kind, rtol, rtol * 1e-2, order};
  static const std::vector<double> exact = Run({IntegratorKind::kExact, 0, 0, 0});
  std::vector<double> phi;
  for (auto _ : state) {
    phi = Run(ip);
    benchmark::DoNotOptimize(phi.data());
  }
  double err = 0, scale = 0;
  for (size_t k = 0; k < exact.size(); ++k) {
    err = std::max(err, std::abs(phi[k] - exact[k]));
    scale = std::max(scale, std::abs(exact[k]));
  }
  state.counters["rel_err"] = err / scale;
  state.SetLabel(cybercue::aircraft::ToString(kind) + " order " + std::to_string(order) + " rtol 1e-" +
                 std::to_string(state.range(2)) + " atol 1e-" + std::to_string(state.range(2) + 2));
}

constexpr int kArk = static_cast<int>(IntegratorKind::kArkode);
constexpr int kCv = static_cast<int>(IntegratorKind::kCvode);
BENCHMARK(BM_Integrator)
    ->Args({kArk, 0, 8})
    ->Args({kArk, 0, 10})
    ->Args({kArk, 5, 8})
    ->Args({kArk, 5, 10})
    ->Args({kArk, 8, 8})
    ->Args({kCv, 0, 8})
    ->Args({kCv, 0, 10})
    ->Args({kCv, 0, 11})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
