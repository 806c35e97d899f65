// Monte Carlo over seeds: 1000 identifications of simulated pilots on records
// as labs deliver them, with 0 NLopt bound errors ("bounds 3 fail 0.02 <= 1.5
// <= 1.5": a start point a rounding error outside a bound, which NLopt
// refuses) and 0 failures of any other kind.
//   - Eight cases: four controlled elements (the shipped config's aircraft,
//     a gain with a 0.01 s lag, 2/s and 4/s^2; pilots as in
//     config/experiments/controlled-elements.yaml) x {no motion, (1, 0.5)}.
//   - Human-like remnant: n = K_n/(1 + T_n s) w with T_n drawn from 1..3 s
//     (AR(1) pole exp(-dt/T_n) = 0.990..0.997, beyond the noise model's
//     unit-root threshold 0.980) and sigma_n = kRemnantShare x the
//     noise-free run's RMS u.
//   - Mid-flight starts: 8192 samples (the window) cut from a 90 s run at a
//     random time 0.12..8.08 s and restarted at t = 0, identified from the
//     first sample with the default initial-state rule (auto: estimate).
//   - Each identification has its own run seed and global-search seed.
// Ten shards of 100 (TEST_P), so ctest -j runs them side by side. Each
// prints one line of counts (errors, failures, quality flags, unit-root
// fallbacks) and its time. Registered only with -DCYBERCUE_LONG_TESTS=ON
// (about 10 min on one core): docs/identification.md has the command and
// today's result.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr int kShards = 10;
constexpr int kPerShard = 100;
constexpr double kRemnantShare = 0.5;  // sigma_n / RMS u of the noise-free run
constexpr size_t kWindow = 8192;       // samples

struct Case {
  const char* name;
  signal::TransferFunction element;  // empty num: the config's aircraft
  const char* condition;
  pilot::PilotParams pilot;
};

pilot::PilotParams Pilot(double K_v, double T_L, double tau_v, double K_m, double zeta_nm) {
  pilot::PilotParams p;
  p.K_v = K_v;
  p.T_L = T_L;
  p.tau_v = tau_v;
  p.K_m = K_m;
  p.tau_m = 0.18;
  p.omega_nm = 10.0;
  p.zeta_nm = zeta_nm;
  return p;
}

std::vector<Case> Cases() {
  const signal::TransferFunction gain{{1.0}, {0.01, 1.0}}, single{{2.0}, {1.0, 0.0}}, dbl{{4.0}, {1.0, 0.0, 0.0}};
  return {
      {"aircraft/no-motion", {}, "no-motion", test::TruePilot("no-motion")},
      {"aircraft/k1-w0.5", {}, "k1-w0.5", test::TruePilot("k1-w0.5")},
      {"gain/no-motion", gain, "no-motion", Pilot(0.25, 0.2, 0.25, 0.0, 0.5)},
      {"gain/k1-w0.5", gain, "k1-w0.5", Pilot(0.25, 0.2, 0.25, 0.5, 0.8)},
      {"single/no-motion", single, "no-motion", Pilot(1.2, 0.15, 0.25, 0.0, 0.5)},
      {"single/k1-w0.5", single, "k1-w0.5", Pilot(1.2, 0.15, 0.25, 1.0, 0.5)},
      {"double/no-motion", dbl, "no-motion", Pilot(0.45, 1.0, 0.28, 0.0, 0.3)},
      {"double/k1-w0.5", dbl, "k1-w0.5", Pilot(0.45, 1.0, 0.28, 1.0, 0.3)},
  };
}

std::vector<task::RunRow> Fly(const config::TaskConfig& cfg, const Case& c, const pilot::PilotParams& p, uint64_t seed,
                              bool remnant) {
  task::TaskParams tp = cfg.task;
  if (!c.element.num.empty()) tp.aircraft_tf = c.element;
  task::RollTrackingTask task(tp, config::ResolveCondition(cfg, c.condition), config::DefaultMotionSetup());
  pilot::SimulatedPilot pilot(p, tp.dt, seed, remnant);
  return task::RunOffline(task, pilot, tp.ticks());
}

// The window cut from rows at sample b, restarted at t = 0.
RunSignals Cut(const std::vector<task::RunRow>& rows, size_t b, const std::string& name) {
  RunSignals r;
  r.name = name;
  for (size_t k = b; k < b + kWindow; ++k) {
    r.t.push_back(static_cast<double>(k - b) / 100.0);
    r.ft.push_back(rows[k].ft);
    r.fd.push_back(rows[k].fd);
    r.phi.push_back(rows[k].phi);
    r.e.push_back(rows[k].e);
    r.phi_w.push_back(rows[k].phi_w);
    r.u.push_back(rows[k].u);
  }
  return r;
}

class BoundMonteCarlo : public ::testing::TestWithParam<int> {};

TEST_P(BoundMonteCarlo, NoBoundErrors) {
  const auto cfg = test::Config();
  const auto cases = Cases();
  // Remnant scale per case: the noise-free run's RMS u over the window.
  std::vector<double> rms_u;
  for (const auto& c : cases) {
    const auto rows = Fly(cfg, c, c.pilot, 1, false);
    double s = 0;
    for (size_t k = rows.size() - kWindow; k < rows.size(); ++k) s += rows[k].u * rows[k].u;
    rms_u.push_back(std::sqrt(s / kWindow));
  }
  int bound_errors = 0, failures = 0, at_bound = 0, near_bound = 0, nonfinite = 0, low_vaf = 0, unit_root = 0,
      output_error = 0;
  std::string first_failure;
  const auto t0 = std::chrono::steady_clock::now();
  for (int j = 0; j < kPerShard; ++j) {
    const int i = GetParam() * kPerShard + j;  // 0..999
    const Case& c = cases[static_cast<size_t>(i) % cases.size()];
    std::mt19937_64 rng(0x5eed0000ull + static_cast<uint64_t>(i));
    pilot::PilotParams p = c.pilot;
    p.remnant.T_n = std::uniform_real_distribution<double>(1.0, 3.0)(rng);
    p.remnant.K_n = kRemnantShare * rms_u[static_cast<size_t>(i) % cases.size()] * std::sqrt(2.0 * p.remnant.T_n);
    const size_t b = std::uniform_int_distribution<size_t>(12, 808)(rng);  // 0.12 .. 8.08 s
    const auto rows = Fly(cfg, c, p, 1000 + static_cast<uint64_t>(i), true);
    const std::string label = std::string(c.name) + " #" + std::to_string(i) + " cut at " + std::to_string(b);
    Options o;
    o.window_start = 0.0;
    o.window_start_explicit = true;
    ApplyTaskForcing(&o, cfg.task);
    o.seed = static_cast<uint64_t>(i) + 1;
    try {
      const Result r = Identify(PrepareData({Cut(rows, b, label)}, o), o);
      at_bound += !r.quality.at_bound.empty();
      if (r.quality.flagged()) {  // which case and parameter, for the record
        std::string f;
        for (const auto& q : r.quality.Reasons()) f += (f.empty() ? "" : "; ") + q;
        std::printf("  flagged: %s: %s\n", label.c_str(), f.c_str());
      }
      near_bound += !r.quality.near_bound.empty();
      nonfinite += !r.quality.nonfinite_se.empty();
      low_vaf += r.quality.low_vaf;
      unit_root += r.noise_model.unit_root;
      output_error += r.noise_model.chosen == "output_error";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      (what.find("bounds") != std::string::npos ? bound_errors : failures) += 1;
      if (first_failure.empty()) first_failure = label + ": " + what;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "shard %d: %d identifications: %d NLopt bound errors, %d other failures; flagged: at_bound %d, "
      "near_bound %d, nonfinite_se %d, low_vaf %d; unit root %d (output error chosen %d); %.1f s\n",
      GetParam(), kPerShard, bound_errors, failures, at_bound, near_bound, nonfinite, low_vaf, unit_root, output_error,
      seconds);
  RecordProperty("bound_errors", bound_errors);
  RecordProperty("at_bound", at_bound);
  EXPECT_EQ(bound_errors, 0) << first_failure;
  EXPECT_EQ(failures, 0) << first_failure;
}

INSTANTIATE_TEST_SUITE_P(Shards, BoundMonteCarlo, ::testing::Range(0, kShards));

}  // namespace
}  // namespace cybercue::ident
