#pragma once
// What the pilot feels: linear models of the vestibular organs, applied per
// axis to a motion time history, and the thresholds a pilot notices.
//
//   canals (x, y, z: roll, pitch, yaw):  w_hat = H_c(s) w        rad/s -> rad/s
//   otoliths (x, y, z):                   f_hat = H_o(s) f        m/s^2 -> m/s^2
// with w the body rate and f the specific force minus its level 1 g (so a
// pilot at rest in level flight feels 0 on both sides; a linear model of the
// total force differs only by the constant H_o(0) g on z, the same for
// aircraft and simulator). Model types (YAML `model`):
//   canals
//     hosman:          H_c(s) = gain s (tau_n s + 1) / ((tau_1 s + 1)(tau_2 s + 1))
//                      (the seed's Hsc on angular acceleration s w; `gain` in s
//                      scales it to rad/s, tau_1 gives unity mid-band gain)
//     telban_cardullo: H_c(s) = tau_l tau_a s^2 / ((tau_l s + 1)(tau_a s + 1)(tau_s s + 1))
//   otoliths
//     telban_cardullo: H_o(s) = k (tau_a s + 1) / ((tau_l s + 1)(tau_s s + 1))
// Time constants in s (> 0), gains dimensionless (> 0, finite).
//
// File (config/perception/*.yaml, loaded by LoadPerceptionFile; unknown keys
// are errors; every error is one line, "<file>:<line>: <key>: <problem>"):
//   name: telban-cardullo-2005
//   canals:   {model: telban_cardullo, tau_l: 5.73, tau_a: 80.0, tau_s: 0.005}
//   otoliths: {model: telban_cardullo, k: 0.4, tau_a: 10.0, tau_l: 5.0, tau_s: 0.016}
//   thresholds:
//     rotation_deg_s: [2.0, 2.0, 1.6]        # p, q, r (> 0)
//     translation_m_s2: [0.06, 0.06, 0.15]   # x, y, z (> 0)
// Offline (after a run): filters allocate at construction; Step() does not.
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "cybercue/washout/lti_filter.h"  // HeldFilter, signal::TransferFunction

namespace cybercue::cueing {

struct OrganModel {
  std::string model;                             // hosman | telban_cardullo
  double gain = 1.0;                             // hosman: s; telban_cardullo canals: unused
  double k = 1.0;                                // otoliths: -
  double tau_n = 0.0, tau_1 = 0.0, tau_2 = 0.0;  // hosman, s
  double tau_l = 0.0, tau_a = 0.0, tau_s = 0.0;  // telban_cardullo, s
};

struct PerceptionModel {
  std::string file;  // where it was loaded from ("" when built in code)
  std::string name;
  OrganModel canals, otoliths;
  std::array<double, 3> rotation_threshold{};     // rad/s, p q r
  std::array<double, 3> translation_threshold{};  // m/s^2, x y z
};

// The transfer functions of the header comment. Throws std::invalid_argument
// for an unknown model or a bad parameter.
signal::TransferFunction CanalTf(const OrganModel& m);
signal::TransferFunction OtolithTf(const OrganModel& m);

// InputError "<file>:<line>: <key>: <problem>" for a bad file.
PerceptionModel LoadPerceptionFile(const std::string& file);
// config/perception/telban-cardullo-2005.yaml of the shipped config.
std::string DefaultPerceptionFile();

// Perceived motion of a 6-channel time history (fx fy fz m/s^2 minus level
// 1 g, p q r rad/s), sampled at dt with the stated hold, from rest.
// Returns 6 columns in the same order and units.
std::array<std::vector<double>, 6> Perceive(const PerceptionModel& m,
                                            const std::array<const std::vector<double>*, 6>& in, double dt,
                                            washout::Hold hold);

// The organ's frequency response for an axis (0..2 fx fy fz: otoliths, 3..5
// p q r: canals) at omega (rad/s).
std::complex<double> OrganResponse(const PerceptionModel& m, int axis, double omega);

// The perceived error of a cue per unit input at omega: a unit sine of the
// aircraft's axis `input` gives the simulator's axis `output` the complex
// amplitude `response` (SI per SI); the aircraft's own motion on that axis is
// 1 when output == input, else 0. Error = |H_out(jw) response - H_in(jw) delta|,
// in the output's SI units per input unit (OMCT points: cueing/omct.h).
double PerceivedError(const PerceptionModel& m, int input, int output, std::complex<double> response, double omega);
// The threshold of an axis (SI: m/s^2 for 0..2, rad/s for 3..5).
double AxisThreshold(const PerceptionModel& m, int axis);

}  // namespace cybercue::cueing
