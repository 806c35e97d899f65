#pragma once
// Closed-loop data for the pilot-model structure tests: a pilot::
// StructuredPilot flying the shipped config's target and disturbance
// multisines on a controlled element of its own (a gain K_c, or a double
// integrator K_c/s^2), no motion:
//   phi[k] = H_c applied to u held over [t_{k-1}, t_k) (zero-order hold), plus fd[k]
//   e[k]   = ft[k] - phi[k]
//   phi_w[k] = phi[k] with `motion` (one-to-one motion), else 0
// The run is flown from rest for `seconds` and the last `window` samples are
// kept with time restarted at 0: a window-only record that starts mid-flight.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cybercue/config/model_file.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "ident_test_support.h"

namespace cybercue::ident::test {

enum class Element { kGain, kDoubleIntegrator };

inline pilot::ModelStructure ShippedModel(const std::string& file) {
  return config::LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/" + file);
}

inline RunSignals FlyElement(const pilot::ModelStructure& m, const std::vector<double>& v, double K_n, Element element,
                             double K_c, uint64_t seed, double seconds = 90.0, size_t window = 8192,
                             bool motion = false, double T_n = 0.2) {
  const auto cfg = Config();
  const double dt = 0.01;
  const size_t n = static_cast<size_t>(std::lround(seconds / dt));
  // Remnant K_n/(1 + T_n s) w: T_n 0.2 s gives an AR(1) pole of 0.95; a
  // human's 1-3 s gives 0.990-0.997, past the noise model's unit-root threshold.
  pilot::StructuredPilot pilot(m, v, {K_n, T_n}, dt, seed, K_n > 0.0);
  RunSignals r;
  r.name = "element-seed" + std::to_string(seed);
  double u_held = 0.0, x = 0.0, xd = 0.0;  // double integrator state (position, rate)
  const size_t b = n - window;
  for (size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    // The element's output at t_k from u held over the previous interval.
    double y;
    if (element == Element::kGain) {
      y = K_c * u_held;
    } else {
      x += xd * dt + 0.5 * K_c * u_held * dt * dt;
      xd += K_c * u_held * dt;
      y = x;
    }
    task::Observation obs;
    obs.k = static_cast<int64_t>(k);
    obs.t = t;
    obs.ft = cfg.task.target.Value(t);
    obs.fd = cfg.task.disturbance.Value(t);
    obs.phi = y + obs.fd;
    obs.e = obs.ft - obs.phi;
    obs.phi_w = motion ? obs.phi : 0.0;
    const double u = pilot.Next(obs);
    if (k >= b) {
      r.t.push_back(static_cast<double>(k - b) * dt);
      r.ft.push_back(obs.ft);
      r.fd.push_back(obs.fd);
      r.e.push_back(obs.e);
      r.phi_w.push_back(obs.phi_w);
      r.u.push_back(u);
      r.phi.push_back(obs.phi);
    }
    u_held = u;
  }
  return r;
}

// Options for a window-only record: the window is the whole record.
inline Options WholeRecord(const pilot::ModelStructure& m) {
  Options o;
  o.window_start = 0.0;
  o.structure = m;
  ApplyTaskForcing(&o, Config().task);
  return o;
}

}  // namespace cybercue::ident::test
