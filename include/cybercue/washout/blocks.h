#pragma once
// Washout building blocks. Each block keeps three things apart:
//   - constant parameters, checked once in the constructor (std::invalid_argument
//     with a message naming the parameter; loaders prefix file and key);
//   - state, which Reset() restores to rest (all zero);
//   - Step(), which runs in the tick: noexcept, no allocation, no locks.
// Sample period dt (s). In the difference equations u is the input and y the
// output at tick k; "units" says how the output unit follows from the input's.
//
// Linear blocks (HighPass, LowPass, Integrator, LinearFilter) are exact
// discretisations of their transfer functions for the stated input hold
// (lti_filter.h): by default an input that is linear between samples
// (first-order hold, LtiFilter), or, with Hold::kZoh, one held constant over
// each sample period. y[k] depends on u up to and including u[k] and the
// first Step() after Reset() sees the filter at rest.
#include <algorithm>
#include <string>
#include <variant>

#include "cybercue/signal/lti.h"
#include "cybercue/washout/lti_filter.h"

namespace cybercue::washout {

// y[k] = k * u[k].  Units: [y] = [k][u].
class Gain {
 public:
  explicit Gain(double k);
  void Reset() noexcept {}
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept { return k_ * u; }
  double k() const { return k_; }

 private:
  double k_;
};

// High-pass filter, unit [y] = [k][u]:
//   order 1:  H(s) = k s / (s + omega)
//   order 2:  H(s) = k s^2 / (s^2 + 2 zeta omega s + omega^2)
//   order 3:  H(s) = k s^3 / ((s^2 + 2 zeta omega s + omega^2)(s + omega_b))
// omega, omega_b in rad/s (> 0), zeta (-) > 0. Discretised exactly for an input
// linear between samples: x[k] = Phi x[k-1] + G0 u[k-1] + G1 (u[k]-u[k-1]),
// y[k] = C x[k] + D u[k] (see LtiFilter). With order 1 and k = K this is the
// seed's Eq. (1) with exactly the coefficients of RollWashoutTf.
// With Hold::kZoh the G1 term is absent (lti_filter.h).
struct HighPassParams {
  int order = 1;
  double omega = 1.0;    // rad/s
  double zeta = 1.0;     // -, orders 2 and 3
  double omega_b = 0.0;  // rad/s, order 3 only
  double k = 1.0;        // -, gain in the numerator
};
class HighPass {
 public:
  HighPass(const HighPassParams& p, double dt, Hold hold = Hold::kLinear);
  static signal::TransferFunction Tf(const HighPassParams& p);
  void Reset() noexcept { f_.Reset(); }
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept { return f_.Step(u); }
  const HighPassParams& params() const { return p_; }

 private:
  HighPassParams p_;
  HeldFilter f_;
};

// Low-pass filter, unit [y] = [k][u]:
//   order 1:  H(s) = k omega / (s + omega)
//   order 2:  H(s) = k omega^2 / (s^2 + 2 zeta omega s + omega^2)
// Discretised like HighPass.
struct LowPassParams {
  int order = 2;
  double omega = 1.0;  // rad/s
  double zeta = 1.0;   // -, order 2
  double k = 1.0;      // -, DC gain
};
class LowPass {
 public:
  LowPass(const LowPassParams& p, double dt, Hold hold = Hold::kLinear);
  static signal::TransferFunction Tf(const LowPassParams& p);
  void Reset() noexcept { f_.Reset(); }
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept { return f_.Step(u); }
  const LowPassParams& params() const { return p_; }

 private:
  LowPassParams p_;
  HeldFilter f_;
};

// Integrator 1/s, exact for the input hold. Units: [y] = [u]*s.
//   linear (trapezoid):   y[0] = 0,  y[k] = y[k-1] + dt/2 (u[k] + u[k-1])
//   zoh (forward Euler):  y[0] = 0,  y[k] = y[k-1] + dt u[k-1]
class Integrator {
 public:
  explicit Integrator(double dt, Hold hold = Hold::kLinear);
  void Reset() noexcept {
    y_ = 0.0;
    prev_ = 0.0;
    started_ = false;
  }
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept {
    if (started_) y_ += zoh_ ? dt_ * prev_ : half_dt_ * (u + prev_);
    started_ = true;
    prev_ = u;
    return y_;
  }

 private:
  double half_dt_, dt_;
  bool zoh_;
  double y_ = 0.0, prev_ = 0.0;
  bool started_ = false;
};

// Rate limit, rate r > 0 in [u]/s:
//   y[-1] = 0,  y[k] = y[k-1] + clamp(u[k] - y[k-1], -r dt, r dt).  [y] = [u].
class RateLimit {
 public:
  RateLimit(double rate, double dt);
  void Reset() noexcept {
    y_ = 0.0;
    active_ = false;
  }
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept {
    const double d = u - y_;
    active_ = d > step_ || d < -step_;
    y_ += std::clamp(d, -step_, step_);
    return y_;
  }
  double rate() const { return rate_; }
  // The last Step() clipped its input's rate.
  bool Active() const noexcept { return active_; }

 private:
  double rate_, step_;
  double y_ = 0.0;
  bool active_ = false;
};

// Magnitude limit, limit L > 0 in [u]:  y[k] = clamp(u[k], -L, L).  [y] = [u].
// A hard clip for shaping a cue (e.g. capping a tilt angle); the platform's
// safety limiter (platform/limiter.h) is the smooth stage that keeps legs in
// range.
class MagnitudeLimit {
 public:
  explicit MagnitudeLimit(double limit);
  void Reset() noexcept { active_ = false; }
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept {
    active_ = u > limit_ || u < -limit_;
    return std::clamp(u, -limit_, limit_);
  }
  double limit() const { return limit_; }
  bool Active() const noexcept { return active_; }

 private:
  double limit_;
  bool active_ = false;
};

// Any proper transfer function H(s), discretised like HighPass. The chain uses
// it for a run of consecutive linear blocks fused into one filter (chain.h).
class LinearFilter {
 public:
  LinearFilter(const signal::TransferFunction& tf, double dt, Hold hold = Hold::kLinear);
  void Reset() noexcept { f_.Reset(); }
  // Runs in the tick: no allocation, no locks.
  double Step(double u) noexcept { return f_.Step(u); }
  const signal::TransferFunction& tf() const { return tf_; }

 private:
  signal::TransferFunction tf_;
  HeldFilter f_;
};

// One block of a channel. std::visit dispatch: no virtual calls, no allocation.
using Block = std::variant<Gain, HighPass, LowPass, Integrator, RateLimit, MagnitudeLimit, LinearFilter>;

// Runs in the tick: no allocation, no locks.
inline double StepBlock(Block& b, double u) noexcept {
  return std::visit([u](auto& blk) noexcept { return blk.Step(u); }, b);
}
// Whether the last Step() of a nonlinear block changed its input (linear
// blocks: never).
inline bool BlockActive(const Block& b) noexcept {
  if (const auto* r = std::get_if<RateLimit>(&b)) return r->Active();
  if (const auto* m = std::get_if<MagnitudeLimit>(&b)) return m->Active();
  return false;
}
inline void ResetBlock(Block& b) noexcept {
  std::visit([](auto& blk) noexcept { blk.Reset(); }, b);
}

}  // namespace cybercue::washout
