#pragma once
// Crossover frequencies, margins and closed-loop stability of the pilot-vehicle
// system of the seed's Fig. 1/4, in continuous time with the delays exact.
//
// With Hc the aircraft (stick to roll, stick gain included), Hw the washout
// Eq. (1), Hpv, Hpm the pilot channels (pilot_model.h):
//   phi = Hc (Hpv e - Hpm Hw phi) + fd,  e = ft - phi
// Breaking the loop at the aircraft input (where fd enters, pre-shaped):
//   disturbance open loop  H_ol,d = Hc (Hpv + Hpm Hw)
// and, for the target, e/ft = 1/(1 + H_ol,t) with
//   target open loop       H_ol,t = Hc Hpv / (1 + Hc Hpm Hw)
// (Zaal et al. 2009, J. Guid. Control Dyn. 32(4); Pool et al. 2010). Both
// loops share the characteristic equation 1 + H_ol,d = 0.
//
// Crossover: where |H_ol(jw)| = 1, found on a log grid and refined by
// bisection; the reported crossover is the highest such frequency (|H_ol| < 1
// above it) and the phase margin is 180 deg + the unwrapped phase there. The
// phase is unwrapped from the low-frequency asymptote (-90 deg per open-loop
// integrator). Gain margin: -20 log10 |H_ol| at the first frequency where the
// unwrapped phase reaches -180 deg.
//
// Stability: Nyquist on the disturbance loop, delays exact, counting the
// closed-loop right-half-plane poles Z = P - (2 dArg - q pi)/(2 pi), where
// dArg is the unwrapped change of arg(1 + H_ol,d(jw)) from w = 0+ to beyond
// the last frequency with |H_ol,d| >= 0.5, q the open-loop poles at s = 0
// (indented to the right) and P the aircraft's right-half-plane poles (pilot
// and washout are stable). Open-loop poles elsewhere on the imaginary axis are
// rejected (std::invalid_argument).
//
// Optional: LoopOptions::hold_dt > 0 multiplies Hc by the zero-order hold of
// the stick, (1 - e^(-s T))/(s T), which the sampled task applies (about T/2
// extra delay; aliasing is neglected).
#include <complex>
#include <vector>

#include "cybercue/pilot/model_structure.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/signal/lti.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::pilot {

struct LoopOptions {
  double w_min = 1e-3;          // rad/s, start of the grid
  double w_max = 1e3;           // rad/s, end of the grid (extended if needed)
  int points_per_decade = 400;  // grid density before refinement
  double hold_dt = 0.0;         // s, stick zero-order hold; 0 = continuous
};

struct LoopMargins {
  double crossover = 0.0;         // rad/s, highest |H_ol| = 1 crossing; NaN if none
  double phase_margin_deg = 0.0;  // deg, at `crossover`; NaN if none
  double phase_crossover = 0.0;   // rad/s, first unwrapped -180 deg; +inf if none
  double gain_margin_db = 0.0;    // dB at `phase_crossover`; +inf if none
  std::vector<double> crossings;  // rad/s, every |H_ol| = 1 crossing, ascending
};

struct LoopFigures {
  LoopMargins disturbance;        // H_ol,d
  LoopMargins target;             // H_ol,t
  int rhp_closed_loop_poles = 0;  // Z from the Nyquist count
  bool stable = false;            // Z == 0
};

// H_ol,d(jw) and H_ol,t(jw) as defined above.
std::complex<double> DisturbanceOpenLoop(const PilotParams& p, const signal::TransferFunction& hc,
                                         const washout::Condition& c, double w, double hold_dt = 0.0);
std::complex<double> TargetOpenLoop(const PilotParams& p, const signal::TransferFunction& hc,
                                    const washout::Condition& c, double w, double hold_dt = 0.0);

// hc: aircraft stick-to-roll transfer function (include the stick gain, e.g.
// signal::Scale(tf, Ks)). Throws std::invalid_argument for an invalid hc or
// open-loop poles on the imaginary axis away from s = 0.
LoopFigures AnalyzeLoop(const PilotParams& p, const signal::TransferFunction& hc, const washout::Condition& c,
                        const LoopOptions& opt = {});
// The same for a pilot-model structure at values v (model_structure.h): Hpv
// its error channel, Hpm its motion channel (0 without one). Throws
// std::invalid_argument for an invalid structure.
LoopFigures AnalyzeLoop(const ModelStructure& m, const std::vector<double>& v, const signal::TransferFunction& hc,
                        const washout::Condition& c, const LoopOptions& opt = {});

}  // namespace cybercue::pilot
