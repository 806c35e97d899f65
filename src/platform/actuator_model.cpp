#include "cybercue/platform/actuator_model.h"

#include <cmath>
#include <numbers>

#include "cybercue/error.h"
#include "cybercue/signal/lti.h"

namespace cybercue::platform {

ActuatorModel::ActuatorModel(const MotionModelParams& p, double dt) {
  if (!(p.bandwidth_hz > 0 && std::isfinite(p.bandwidth_hz))) throw InputError("motion_model.bandwidth_hz must be > 0");
  if (!(p.damping > 0 && std::isfinite(p.damping))) throw InputError("motion_model.damping must be > 0");
  if (!(p.delay_s >= 0 && std::isfinite(p.delay_s))) throw InputError("motion_model.delay_s must be >= 0");
  if (!(dt > 0 && std::isfinite(dt))) throw InputError("motion model: dt must be > 0");
  const double w = 2.0 * std::numbers::pi * p.bandwidth_hz;
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0.0, 1.0, -w * w, -2.0 * p.damping * w;
  B << 0.0, w * w;
  auto make = [&](double h) {
    const auto foh = signal::DiscretizeFoh(A, B, h);
    return Foh{foh.Phi, foh.Gamma0.col(0), foh.Gamma1.col(0)};
  };
  const double d = p.delay_s / dt;
  delay_int_ = static_cast<int>(std::floor(d + 1e-9));
  delay_frac_ = std::max(0.0, d - delay_int_);
  if (delay_frac_ < 1e-9 || delay_frac_ > 1.0 - 1e-9) {
    delay_int_ = static_cast<int>(std::llround(d));
    delay_frac_ = 0.0;
  }
  full_ = make(dt);
  if (delay_frac_ > 0.0) {
    first_ = make(delay_frac_ * dt);
    second_ = make((1.0 - delay_frac_) * dt);
  }
  ring_.assign(static_cast<size_t>(delay_int_) + 3, Legs::Zero());
  Reset(Legs::Zero());
}

void ActuatorModel::Reset(const Legs& legs) noexcept {
  for (auto& r : ring_) r = legs;
  head_ = 0;
  l_ = legs;
  v_.setZero();
}

const Legs& ActuatorModel::Step(const Legs& cmd) noexcept {
  const size_t n = ring_.size();
  head_ = (head_ + 1) % n;
  ring_[head_] = cmd;
  const size_t D = static_cast<size_t>(delay_int_);
  // Samples cmd[k-D], cmd[k-D-1], cmd[k-D-2] (the ring holds D + 3).
  const Legs& c0 = ring_[(head_ + n - D) % n];
  const Legs& c1 = ring_[(head_ + n - D - 1) % n];
  auto advance = [&](const Foh& f, int i, double u0, double u1) {
    const Eigen::Vector2d x(l_[i], v_[i]);
    const Eigen::Vector2d xn = f.phi * x + f.g0 * u0 + f.g1 * (u1 - u0);
    l_[i] = xn[0];
    v_[i] = xn[1];
  };
  if (delay_frac_ == 0.0) {
    for (int i = 0; i < 6; ++i) advance(full_, i, c1[i], c0[i]);
  } else {
    // Over [t_{k-1}, t_k] the delayed input runs from u(k-1-D-f) through the
    // sample cmd[k-1-D] (at f dt) to u(k-D-f): two linear pieces.
    const Legs& c2 = ring_[(head_ + n - D - 2) % n];
    const double f = delay_frac_;
    for (int i = 0; i < 6; ++i) {
      const double u_start = (1.0 - f) * c1[i] + f * c2[i];
      const double u_end = (1.0 - f) * c0[i] + f * c1[i];
      advance(first_, i, u_start, c1[i]);
      advance(second_, i, c1[i], u_end);
    }
  }
  return l_;
}

}  // namespace cybercue::platform
