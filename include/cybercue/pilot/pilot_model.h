#pragma once
// The multimodal pilot model of the seed's Fig. 4 (Hosman 1996):
//   u = Hpv(s) e - Hpm(s) phi_w + n
//   Hpv = K_v (1 + T_L s) e^(-tau_v s) Hnm
//   Hpm = K_m s^2 Hsc e^(-tau_m s) Hnm
//   Hsc = (1 + 0.11 s) / ((1 + 5.9 s)(1 + 0.005 s))     semicircular canals
//   Hnm = omega_nm^2 / (s^2 + 2 zeta_nm omega_nm s + omega_nm^2)
//   n   = K_n / (1 + T_n s) w,  w white noise of unit two-sided spectral
//         density, sampled exactly (definition in simulated_pilot.h)
// Units: seconds, rad/s; e and phi_w in rad, u in the stick's unit.
// Shared by the simulated pilot (pilot/) and the identifier (ident/).
#include <complex>
#include <string>

#include "cybercue/signal/lti.h"

namespace cybercue::pilot {

struct RemnantParams {
  double K_n = 0.0;  // rad s^0.5: sigma_n = K_n / sqrt(2 T_n) rad
  double T_n = 0.2;  // s, remnant filter time constant
};

struct PilotParams {
  double K_v = 1.5;        // -, visual gain
  double T_L = 0.4;        // s, visual lead
  double tau_v = 0.28;     // s, visual delay
  double K_m = 0.0;        // -, motion gain
  double tau_m = 0.18;     // s, motion delay
  double omega_nm = 10.0;  // rad/s
  double zeta_nm = 0.25;   // -
  RemnantParams remnant;
};

// Rational parts without the delays.
signal::TransferFunction NeuromuscularTf(const PilotParams& p);
signal::TransferFunction SemicircularCanalTf();
signal::TransferFunction VisualTf(const PilotParams& p);  // K_v (1+T_L s) Hnm
signal::TransferFunction MotionTf(const PilotParams& p);  // K_m s^2 Hsc Hnm

// Full frequency responses, delays included.
std::complex<double> Hpv(const PilotParams& p, double omega);
std::complex<double> Hpm(const PilotParams& p, double omega);

}  // namespace cybercue::pilot
