#include "cybercue/signal/multisine.h"

#include <cmath>

namespace cybercue::signal {

double Multisine::Value(double t) const noexcept {
  double acc = 0.0;
  for (size_t k = 0; k < omega.size(); ++k) acc += amplitude[k] * std::sin(omega[k] * t + phase[k]);
  return acc;
}

double Multisine::Derivative(double t) const noexcept {
  double acc = 0.0;
  for (size_t k = 0; k < omega.size(); ++k) acc += amplitude[k] * omega[k] * std::cos(omega[k] * t + phase[k]);
  return acc;
}

}  // namespace cybercue::signal
