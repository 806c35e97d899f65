#include "cybercue/pilot/pilot_model.h"

#include <cmath>

namespace cybercue::pilot {

signal::TransferFunction NeuromuscularTf(const PilotParams& p) {
  const double w = p.omega_nm;
  return {{w * w}, {1.0, 2.0 * p.zeta_nm * w, w * w}};
}

signal::TransferFunction SemicircularCanalTf() {
  // (1 + 0.11 s) / ((1 + 5.9 s)(1 + 0.005 s))
  return {{0.11, 1.0}, signal::PolyMul({5.9, 1.0}, {0.005, 1.0})};
}

signal::TransferFunction VisualTf(const PilotParams& p) {
  return signal::Series({{p.K_v * p.T_L, p.K_v}, {1.0}}, NeuromuscularTf(p));
}

signal::TransferFunction MotionTf(const PilotParams& p) {
  const signal::TransferFunction s2{{p.K_m, 0.0, 0.0}, {1.0}};
  return signal::Series(signal::Series(s2, SemicircularCanalTf()), NeuromuscularTf(p));
}

std::complex<double> Hpv(const PilotParams& p, double omega) {
  return signal::FrequencyResponse(VisualTf(p), omega) * std::exp(std::complex<double>(0.0, -omega * p.tau_v));
}

std::complex<double> Hpm(const PilotParams& p, double omega) {
  return signal::FrequencyResponse(MotionTf(p), omega) * std::exp(std::complex<double>(0.0, -omega * p.tau_m));
}

}  // namespace cybercue::pilot
