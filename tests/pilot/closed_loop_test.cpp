// The closed loop flown by the simulated pilot, checked against the
// continuous-time loop algebra (loop_analysis.h) and basic performance:
//  * remnant off: at every target line E/Ft = 1/(1 + H_ol,t(jw)) and at every
//    disturbance line E/Fd = -1/(1 + H_ol,d(jw)), from the DFT of the last
//    8192 samples (whole periods of every line) -- the simulation with its
//    fractional delays, FOH channels and held stick against the analysis;
//  * remnant on: RMS e well below RMS(ft + fd), no growth over 90 s, and the
//    remnant's share of u (1 - VAF of the true model) near the seed's 80 %;
//  * an unstable pilot (per Nyquist) diverges in the simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::pilot {
namespace {

// Relative error of the closed-loop line ratios. What remains between the
// sampled loop and the continuous analysis with the stick hold is the FOH gain
// of the pilot and washout channels (~ (w dt)^2/12: 3e-4 at 6 rad/s, 2.6e-3 at
// 17.6 rad/s) and aliasing of the held stick through Hc (< 1e-4).
constexpr double kLineRelTol = 5e-3;
constexpr double kRmsRatioMax = 0.75;  // RMS e / RMS(ft + fd)
constexpr double kGrowthMax = 1.5;     // RMS e (last 20 s) / RMS e (20-40 s)
constexpr double kVafLo = 0.70, kVafHi = 0.90;

config::TaskConfig Config() { return config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml"); }

std::complex<double> Dft(const std::vector<double>& x, size_t start, size_t n, double w, double dt) {
  std::complex<double> s = 0;
  for (size_t k = 0; k < n; ++k) s += x[start + k] * std::polar(1.0, -w * (start + k) * dt);
  return s;
}

double Rms(const std::vector<double>& x, size_t from, size_t to) {
  double s = 0;
  for (size_t k = from; k < to; ++k) s += x[k] * x[k];
  return std::sqrt(s / static_cast<double>(to - from));
}

// A pilot wrapper that records the remnant it added at each tick.
class Recording final : public task::StickSource {
 public:
  explicit Recording(SimulatedPilot* p) : p_(p) { n_.reserve(9000); }
  void Reset() override {
    p_->Reset();
    n_.clear();
  }
  double Next(const task::Observation& o) noexcept override {
    const double u = p_->Next(o);
    n_.push_back(p_->last_remnant());  // reserved: no allocation
    return u;
  }
  std::vector<double> n_;

 private:
  SimulatedPilot* p_;
};

struct Signals {
  std::vector<double> ft, fd, e, u, n;
};

Signals Fly(const config::TaskConfig& cfg, const washout::Condition& cond, const PilotParams& p, bool remnant,
            uint64_t seed = 1) {
  task::RollTrackingTask task(cfg.task, cond, config::DefaultMotionSetup());
  SimulatedPilot pilot(p, cfg.task.dt, seed, remnant);
  Recording rec(&pilot);
  const auto rows = task::RunOffline(task, rec, cfg.task.ticks());
  Signals s;
  for (const auto& r : rows) {
    s.ft.push_back(r.ft);
    s.fd.push_back(r.fd);
    s.e.push_back(r.e);
    s.u.push_back(r.u);
  }
  s.n = rec.n_;
  return s;
}

class PilotClosedLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(PilotClosedLoop, LinesMatchLoopAnalysis) {
  const auto cfg = Config();
  const auto cond = config::ResolveCondition(cfg, GetParam());
  const PilotParams p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  const Signals s = Fly(cfg, cond, p, /*remnant=*/false);
  const double dt = cfg.task.dt;
  const size_t n = static_cast<size_t>(cfg.task.window_ticks());
  const size_t start = s.e.size() - n;
  const auto hc = signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain);
  double worst = 0;
  for (double w : cfg.task.target.omega) {
    const auto ratio = Dft(s.e, start, n, w, dt) / Dft(s.ft, start, n, w, dt);
    const auto expect = 1.0 / (1.0 + TargetOpenLoop(p, hc, cond, w, dt));
    const double err = std::abs(ratio - expect) / std::abs(expect);
    worst = std::max(worst, err);
    EXPECT_LT(err, kLineRelTol) << "target line " << w << " rad/s";
  }
  for (double w : cfg.task.disturbance.omega) {
    const auto ratio = Dft(s.e, start, n, w, dt) / Dft(s.fd, start, n, w, dt);
    const auto expect = -1.0 / (1.0 + DisturbanceOpenLoop(p, hc, cond, w, dt));
    const double err = std::abs(ratio - expect) / std::abs(expect);
    worst = std::max(worst, err);
    EXPECT_LT(err, kLineRelTol) << "disturbance line " << w << " rad/s";
  }
  std::printf("%s: worst line error %.2e\n", GetParam(), worst);
}

TEST_P(PilotClosedLoop, TracksStablyWithPlausibleRemnant) {
  const auto cfg = Config();
  const auto cond = config::ResolveCondition(cfg, GetParam());
  const PilotParams p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  const Signals s = Fly(cfg, cond, p, /*remnant=*/true, 2024);
  const size_t N = s.e.size(), n = static_cast<size_t>(cfg.task.window_ticks()), start = N - n;
  std::vector<double> f(N);
  for (size_t k = 0; k < N; ++k) f[k] = s.ft[k] + s.fd[k];
  for (double v : s.u) ASSERT_TRUE(std::isfinite(v));
  const double ratio = Rms(s.e, start, N) / Rms(f, start, N);
  EXPECT_LT(ratio, kRmsRatioMax);
  const size_t per_s = static_cast<size_t>(std::lround(1.0 / cfg.task.dt));
  EXPECT_LT(Rms(s.e, N - 20 * per_s, N) / Rms(s.e, 20 * per_s, 40 * per_s), kGrowthMax);
  // VAF of the true model: u - model(e, phi_w) = n exactly.
  double nu = 0, uu = 0, nm = 0, um = 0;
  for (size_t k = start; k < N; ++k) nm += s.n[k], um += s.u[k];
  nm /= n, um /= n;
  for (size_t k = start; k < N; ++k) nu += (s.n[k] - nm) * (s.n[k] - nm), uu += (s.u[k] - um) * (s.u[k] - um);
  const double vaf = 1.0 - nu / uu;
  EXPECT_GT(vaf, kVafLo);
  EXPECT_LT(vaf, kVafHi);
  std::printf("%s: RMS e/RMS(ft+fd) %.3f, RMS e %.3f deg, RMS u %.3f deg, remnant share %.1f %%, VAF %.1f %%\n",
              GetParam(), ratio, Rms(s.e, start, N) * 180 / std::numbers::pi,
              Rms(s.u, start, N) * 180 / std::numbers::pi, 100 * nu / uu, 100 * vaf);
}

INSTANTIATE_TEST_SUITE_P(AllConditions, PilotClosedLoop,
                         ::testing::Values("no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"), [](const auto& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

TEST(PilotClosedLoopUnstable, NyquistUnstablePilotDiverges) {
  const auto cfg = Config();
  const auto cond = config::ResolveCondition(cfg, "no-motion");
  PilotParams p = config::LoadPilotFile(config::DefaultPilotFile(cfg, cond));
  p.K_v = 4.0;  // well past the 4.6 dB gain margin
  const auto hc = signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain);
  ASSERT_FALSE(AnalyzeLoop(p, hc, cond).stable);
  bool diverged = false;
  try {
    const Signals s = Fly(cfg, cond, p, false);
    const size_t N = s.e.size();
    diverged = !std::isfinite(s.e.back()) || Rms(s.e, N - 1000, N) > 100.0 * Rms(s.e, 1000, 2000);
  } catch (const std::runtime_error&) {
    diverged = true;  // the integrator gave up on the exploding state
  }
  EXPECT_TRUE(diverged);
}

}  // namespace
}  // namespace cybercue::pilot
