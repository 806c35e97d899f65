#pragma once
// A delayed linear channel  y = H(s) e^(-tau s) x,  evaluated on samples.
//
// The delay is fractional: with tau/dt = m + d (m integer, 0 <= d < 1) the
// delayed input at t_k is x(t_k - tau), interpolated from the samples by a
// 4-point Lagrange (cubic) polynomial through x[k-m-2 .. k-m+1]; for m = 0 a
// 3-point quadratic through x[k-2 .. k] is used (a causal extrapolation).
// Cubic interpolation keeps the delay exact to well below 1 ms and its gain
// error below (w dt)^4/24 of the signal, so delays are continuous parameters,
// not whole samples. H(s) is then applied with the first-order-hold exact
// discretisation of LtiFilter. Sample period dt in s; units are the signal's.
//
// Parameters (H, tau, dt) are fixed at construction; Reset() returns to rest
// (x = 0 before t = 0); Step() never allocates.
#include <vector>

#include "cybercue/signal/lti.h"
#include "cybercue/signal/lti_filter.h"

namespace cybercue::signal {

class FractionalDelay {
 public:
  FractionalDelay() = default;
  // tau >= 0 s, dt > 0 s.
  FractionalDelay(double tau, double dt);
  void Reset() noexcept;
  // Pushes x[k] and returns x(t_k - tau). Runs in the tick: no allocation.
  double Step(double x) noexcept;
  double delay() const { return tau_; }

 private:
  double At(long back) const noexcept;  // x[k - back], 0 before the start
  double tau_ = 0.0;
  long m_ = 0;
  double w_[4] = {0, 0, 0, 0};
  std::vector<double> buf_;
  long head_ = 0;   // index of the newest sample
  long count_ = 0;  // samples pushed (saturating at buffer size)
};

class DelayedLti {
 public:
  DelayedLti() = default;
  DelayedLti(const TransferFunction& tf, double tau, double dt);
  void Reset() noexcept;
  // Runs in the tick: no allocation, no locks.
  double Step(double x) noexcept { return filter_.Step(delay_.Step(x)); }

 private:
  FractionalDelay delay_;
  LtiFilter filter_;
};

// Batch form for offline use (identifier): y[k] for every x[k].
std::vector<double> SimulateDelayedLti(const TransferFunction& tf, double tau, double dt, const std::vector<double>& x);

}  // namespace cybercue::signal
