#include "cybercue/washout/blocks.h"

#include <cmath>
#include <stdexcept>

namespace cybercue::washout {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }
void CheckDt(double dt) { Require(PositiveFinite(dt), "dt must be finite and > 0"); }

}  // namespace

Gain::Gain(double k) : k_(k) { Require(std::isfinite(k), "k must be finite"); }

signal::TransferFunction HighPass::Tf(const HighPassParams& p) {
  Require(p.order >= 1 && p.order <= 3, "order must be 1, 2 or 3");
  Require(std::isfinite(p.k), "k must be finite");
  Require(PositiveFinite(p.omega), "omega must be finite and > 0 (rad/s)");
  if (p.order == 1) return {{p.k, 0.0}, {1.0, p.omega}};
  Require(PositiveFinite(p.zeta), "zeta must be finite and > 0");
  const std::vector<double> quad{1.0, 2.0 * p.zeta * p.omega, p.omega * p.omega};
  if (p.order == 2) return {{p.k, 0.0, 0.0}, quad};
  Require(PositiveFinite(p.omega_b), "omega_b must be finite and > 0 (rad/s) for order 3");
  return {{p.k, 0.0, 0.0, 0.0}, signal::PolyMul(quad, {1.0, p.omega_b})};
}

HighPass::HighPass(const HighPassParams& p, double dt, Hold hold) : p_(p) {
  CheckDt(dt);
  f_ = HeldFilter(Tf(p), dt, hold);
}

signal::TransferFunction LowPass::Tf(const LowPassParams& p) {
  Require(p.order >= 1 && p.order <= 2, "order must be 1 or 2");
  Require(std::isfinite(p.k), "k must be finite");
  Require(PositiveFinite(p.omega), "omega must be finite and > 0 (rad/s)");
  if (p.order == 1) return {{p.k * p.omega}, {1.0, p.omega}};
  Require(PositiveFinite(p.zeta), "zeta must be finite and > 0");
  return {{p.k * p.omega * p.omega}, {1.0, 2.0 * p.zeta * p.omega, p.omega * p.omega}};
}

LowPass::LowPass(const LowPassParams& p, double dt, Hold hold) : p_(p) {
  CheckDt(dt);
  f_ = HeldFilter(Tf(p), dt, hold);
}

Integrator::Integrator(double dt, Hold hold) : half_dt_(0.5 * dt), dt_(dt), zoh_(hold == Hold::kZoh) { CheckDt(dt); }

RateLimit::RateLimit(double rate, double dt) : rate_(rate), step_(rate * dt) {
  CheckDt(dt);
  Require(PositiveFinite(rate), "rate must be finite and > 0");
}

LinearFilter::LinearFilter(const signal::TransferFunction& tf, double dt, Hold hold) : tf_(tf) {
  CheckDt(dt);
  signal::ValidateTransferFunction(tf);
  f_ = HeldFilter(tf, dt, hold);
}

MagnitudeLimit::MagnitudeLimit(double limit) : limit_(limit) {
  Require(PositiveFinite(limit), "limit must be finite and > 0");
}

}  // namespace cybercue::washout
