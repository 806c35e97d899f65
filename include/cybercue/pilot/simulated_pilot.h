#pragma once
// The simulated pilot of the seed's Fig. 4 as a stick source, and its files.
//
// At tick k (sample period dt, t_k = k dt) the pilot sees e[k] and phi_w[k]
// (rad) and returns the stick (rad, roll-equivalent aircraft input):
//   u[k] = V.Step(e[k]) - M.Step(phi_w[k]) + n[k]
//   V = signal::DelayedLti(VisualTf(p), tau_v, dt)   K_v (1+T_L s) Hnm e^(-tau_v s)
//   M = signal::DelayedLti(MotionTf(p), tau_m, dt)   K_m s^2 Hsc Hnm e^(-tau_m s)
// so each channel is the continuous-time channel evaluated at the sample
// instants: the delay is fractional (cubic Lagrange), H(s) is discretised
// exactly for an input linear between samples (first-order hold). The
// identifier evaluates the same channels with signal::SimulateDelayedLti, so
// a noise-free simulated pilot is reproduced by the model to rounding.
// The task then holds u[k] over [t_k, t_{k+1}) (zero-order hold); that hold
// belongs to the task, not to the pilot, and adds dt/2 of effective loop delay
// (see loop_analysis.h, LoopOptions::hold_dt).
//
// Remnant n (see Remnant below): a first-order Gauss-Markov process, the
// continuous n = K_n/(1 + T_n s) w with w Gaussian white noise of unit
// two-sided spectral density (E[w(t)w(t')] = delta(t-t')), sampled exactly:
//   n[k+1] = a n[k] + sigma sqrt(1 - a^2) g[k],  a = exp(-dt/T_n),
//   sigma^2 = K_n^2 / (2 T_n)   (stationary variance, rad^2),
//   S_nn(omega) = K_n^2 / (1 + omega^2 T_n^2)   (two-sided, rad^2 s),
// g[k] independent N(0,1) from the deterministic generator below. n[0] is drawn
// from the stationary distribution, so n is stationary from t = 0. Its
// statistics at the samples do not depend on dt.
#include <cstdint>
#include <string>

#include <vector>

#include "cybercue/pilot/model_structure.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/signal/delayed_lti.h"
#include "cybercue/task/stick_source.h"

namespace cybercue::pilot {

// Deterministic Gaussian generator: xoshiro256** seeded through splitmix64,
// Box-Muller on 53-bit uniforms in (0, 1]. Same seed -> same sequence on
// every run and compiler (no std:: distributions, whose algorithms differ
// between standard libraries); only std::log/sqrt/cos/sin of the platform's
// libm are used.
class GaussianNoise {
 public:
  explicit GaussianNoise(uint64_t seed = 0) { Seed(seed); }
  void Seed(uint64_t seed) noexcept;
  uint64_t NextU64() noexcept;
  double Uniform() noexcept;  // in (0, 1]
  // Runs in the tick: no allocation, no locks.
  double Next() noexcept;  // N(0, 1)

 private:
  uint64_t s_[4] = {0, 0, 0, 0};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// The remnant process defined at the top of this file.
class Remnant {
 public:
  Remnant() = default;
  Remnant(const RemnantParams& p, double dt, uint64_t seed);
  void Reset() noexcept;  // reseeds: the same sequence again
  // n[k] for the next tick (rad). Runs in the tick: no allocation, no locks.
  double Step() noexcept;
  double stationary_sigma() const { return sigma_; }  // rad
  double pole() const { return a_; }                  // a = exp(-dt/T_n)

 private:
  GaussianNoise rng_;
  uint64_t seed_ = 0;
  double a_ = 0.0, sigma_ = 0.0, drive_ = 0.0;
  double n_ = 0.0;
  bool started_ = false;
};

class SimulatedPilot final : public task::StickSource {
 public:
  // dt in s. remnant_on = false gives n = 0 whatever K_n (then the seed has no
  // effect). Throws std::invalid_argument for bad parameters (use
  // LoadPilotFile for user input).
  SimulatedPilot(const PilotParams& params, double dt, uint64_t seed, bool remnant_on);
  SimulatedPilot(const SimulatedPilot&) = delete;
  SimulatedPilot& operator=(const SimulatedPilot&) = delete;

  // Back to rest, remnant reseeded: a new run repeats the previous one.
  void Reset() override;
  // u[k] in rad. Runs in the tick: no allocation, no locks.
  double Next(const task::Observation& obs) noexcept override;

  // The parts of the last u (rad): u = visual - motion + remnant.
  double last_visual() const { return visual_out_; }
  double last_motion() const { return motion_out_; }
  double last_remnant() const { return remnant_out_; }
  const PilotParams& params() const { return params_; }

 private:
  PilotParams params_;
  bool remnant_on_;
  signal::DelayedLti visual_;
  signal::DelayedLti motion_;
  Remnant remnant_;
  double visual_out_ = 0.0, motion_out_ = 0.0, remnant_out_ = 0.0;
};

// A simulated pilot of any pilot-model structure (model_structure.h) at
// parameter values v (the structure's order), built as SimulatedPilot:
//   u[k] = V.Step(e[k]) - M.Step(phi_w[k]) + n[k]
//   V = signal::DelayedLti(ChannelTf(error channel), tau, dt)
//   M = the same of the motion channel (absent: 0)
// ChannelTf includes the motion channel's derivative (s, s^2 of phi_w) and
// vestibular block, so the channel sees phi_w itself.
class StructuredPilot final : public task::StickSource {
 public:
  // Throws std::invalid_argument for an invalid structure or values (not
  // finite, outside the bounds is allowed: the bounds are the identifier's).
  StructuredPilot(const ModelStructure& model, const std::vector<double>& values, const RemnantParams& remnant,
                  double dt, uint64_t seed, bool remnant_on);
  StructuredPilot(const StructuredPilot&) = delete;
  StructuredPilot& operator=(const StructuredPilot&) = delete;

  void Reset() override;
  // u[k] in rad. Runs in the tick: no allocation, no locks.
  double Next(const task::Observation& obs) noexcept override;
  double last_visual() const { return visual_out_; }
  double last_motion() const { return motion_out_; }
  double last_remnant() const { return remnant_out_; }

 private:
  bool remnant_on_, has_motion_;
  signal::DelayedLti visual_, motion_;
  Remnant remnant_;
  double visual_out_ = 0.0, motion_out_ = 0.0, remnant_out_ = 0.0;
};

}  // namespace cybercue::pilot
