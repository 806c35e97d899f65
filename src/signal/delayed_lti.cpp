#include "cybercue/signal/delayed_lti.h"

#include <cmath>
#include <stdexcept>

namespace cybercue::signal {

FractionalDelay::FractionalDelay(double tau, double dt) : tau_(tau) {
  if (!(tau >= 0.0) || !std::isfinite(tau)) throw std::invalid_argument("delay must be >= 0 and finite");
  if (!(dt > 0.0)) throw std::invalid_argument("dt must be > 0");
  const double r = tau / dt;
  m_ = static_cast<long>(std::floor(r));
  double d = r - static_cast<double>(m_);
  if (d > 1.0 - 1e-12) {  // tau a whole number of samples up to rounding
    ++m_;
    d = 0.0;
  }
  if (m_ >= 1) {
    // Nodes at offsets (in samples, relative to t_k - m dt): -2, -1, 0, +1 ->
    // x[k-m-2], x[k-m-1], x[k-m], x[k-m+1]; evaluation point s = -d.
    const double s = -d;
    const double n[4] = {-2.0, -1.0, 0.0, 1.0};
    for (int i = 0; i < 4; ++i) {
      double w = 1.0;
      for (int j = 0; j < 4; ++j)
        if (j != i) w *= (s - n[j]) / (n[i] - n[j]);
      w_[i] = w;
    }
  } else {
    // m = 0: quadratic through x[k-2], x[k-1], x[k] at s = -d.
    const double s = -d;
    const double n[3] = {-2.0, -1.0, 0.0};
    for (int i = 0; i < 3; ++i) {
      double w = 1.0;
      for (int j = 0; j < 3; ++j)
        if (j != i) w *= (s - n[j]) / (n[i] - n[j]);
      w_[i + 1] = w;  // w_[1..3] <-> x[k-2], x[k-1], x[k]
    }
    w_[0] = 0.0;
  }
  buf_.assign(static_cast<size_t>(m_ + 4), 0.0);
  Reset();
}

void FractionalDelay::Reset() noexcept {
  for (double& v : buf_) v = 0.0;
  head_ = static_cast<long>(buf_.size()) - 1;
  count_ = 0;
}

double FractionalDelay::At(long back) const noexcept {
  if (back >= count_) return 0.0;  // at rest before t = 0
  const long n = static_cast<long>(buf_.size());
  return buf_[static_cast<size_t>(((head_ - back) % n + n) % n)];
}

double FractionalDelay::Step(double x) noexcept {
  if (buf_.empty()) return x;
  const long n = static_cast<long>(buf_.size());
  head_ = (head_ + 1) % n;
  buf_[static_cast<size_t>(head_)] = x;
  if (count_ < n) ++count_;
  if (m_ >= 1) {
    // x[k-m-2], x[k-m-1], x[k-m], x[k-m+1]
    return w_[0] * At(m_ + 2) + w_[1] * At(m_ + 1) + w_[2] * At(m_) + w_[3] * At(m_ - 1);
  }
  return w_[1] * At(2) + w_[2] * At(1) + w_[3] * At(0);
}

DelayedLti::DelayedLti(const TransferFunction& tf, double tau, double dt) : delay_(tau, dt), filter_(tf, dt) {}

void DelayedLti::Reset() noexcept {
  delay_.Reset();
  filter_.Reset();
}

std::vector<double> SimulateDelayedLti(const TransferFunction& tf, double tau, double dt,
                                       const std::vector<double>& x) {
  DelayedLti ch(tf, tau, dt);
  std::vector<double> y(x.size());
  for (size_t k = 0; k < x.size(); ++k) y[k] = ch.Step(x[k]);
  return y;
}

}  // namespace cybercue::signal
