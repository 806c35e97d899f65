#pragma once
// The washout a run was flown with, inferred from the run itself:
// the seed's Eq. (1), phi_w = K s/(s + omega) phi, i.e.
//   d(phi_w)/dt = K d(phi)/dt - omega phi_w,
// integrated from the first sample (so the filter's initial state drops out):
//   phi_w(t) - phi_w(t_0) = K (phi(t) - phi(t_0)) - omega * int_{t_0}^{t} phi_w dt,
// linear in (K, omega): ordinary least squares over every sample, the
// integral by the trapezoidal rule (error O(dt^2 w^2), < 0.1 % at the
// highest forcing frequency and 100 Hz). Units: phi, phi_w in rad, dt in s,
// omega in rad/s. Runs with phi_w = 0 throughout are "no motion" (K = 0,
// omega not defined: NaN). Offline only.
#include <string>
#include <vector>

namespace cybercue::ident {

struct WashoutEstimate {
  double K = 0.0;        // -, washout gain
  double omega = 0.0;    // rad/s, break frequency; NaN when no motion
  double rms_fit = 0.0;  // rad, rms residual of the integrated equation
  bool no_motion() const { return K == 0.0; }
};

// Least-squares fit of Eq. (1) to one run. phi and phi_w of equal length (>= 3).
WashoutEstimate EstimateWashout(const std::vector<double>& phi, const std::vector<double>& phi_w, double dt);

// Two runs were flown with the same washout when (max over both runs)
//   |K_a - K_b| <= kWashoutTolK_abs + kWashoutTolK_rel * max(K_a, K_b)     and
//   |omega_a - omega_b| <= kWashoutTolOmega_abs + kWashoutTolOmega_rel * max(omega_a, omega_b),
// omega compared only when both runs have motion; a no-motion run matches
// only another no-motion run.
inline constexpr double kWashoutTolKAbs = 0.02;      // -
inline constexpr double kWashoutTolKRel = 0.02;      // -
inline constexpr double kWashoutTolOmegaAbs = 0.02;  // rad/s
inline constexpr double kWashoutTolOmegaRel = 0.05;  // -
bool SameWashout(const WashoutEstimate& a, const WashoutEstimate& b);

// Throws InputError naming the first mismatching pair of files and their K
// and omega, e.g. "runs a.csv (K 1, omega 0.5 rad/s) and b.csv (K 1, omega 0
// rad/s) were flown with different washouts (Eq. (1)); average runs of one
// condition only". names and estimates have equal length.
void CheckSameWashout(const std::vector<std::string>& names, const std::vector<WashoutEstimate>& estimates);

// "K 1, omega 0.5 rad/s" or "no motion".
std::string DescribeWashout(const WashoutEstimate& w);

}  // namespace cybercue::ident
