#pragma once
// Offline simulation of the pilot model's channels from sampled inputs, for
// the identifier. Offline, the whole record is known, so the input between
// samples is reconstructed non-causally and to higher order than the
// real-time pilot's first-order hold:
//
//  * CubicHold: the input on [t_k, t_k+1] is the cubic through the four
//    samples k-1..k+2 (one-sided stencils k..k+3 at the start and k-2..k+1 at
//    the end of the record). H(s) is discretised exactly for that piecewise
//    cubic (Van Loan augmented matrix exponential), so the only error is the
//    reconstruction's, O((w dt)^4): below 2e-5 relative at 17.6 rad/s, 100 Hz,
//    against 2.6e-3 for a first-order hold.
//  * DelayedSample: z(t_k - tau) from samples of z by the centred 4-point
//    Lagrange cubic around the fractional position (z = 0 before t = 0).
//
// A delay commutes with H(s), so the identifier filters first and delays the
// (smoother) filter output. The system starts at rest at the first sample,
// t_0, with the input taking its sampled value there (a step at t_0 if the
// first sample is nonzero, as for a display that switches on at t = 0).
// Sample period dt in s; signal units are passed through.
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "cybercue/signal/lti.h"

namespace cybercue::ident {

// State update for one interval given the four stencil samples:
//   x[k+1] = Phi x[k] + W * (x_in at the stencil),
// for the three stencils (start, interior, end).
struct CubicHoldDiscretization {
  Eigen::MatrixXd Phi;
  std::array<Eigen::MatrixXd, 3> W;  // n x 4 each: [start, interior, end]
};
CubicHoldDiscretization DiscretizeCubicHold(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, double dt);

// y[k] = (H x)(t_k) for every sample of x, H proper, from rest at t_0.
std::vector<double> FilterCubicHold(const signal::TransferFunction& tf, double dt, const std::vector<double>& x);

// z(t_k - tau) for k in [begin, end) written to out[k - begin]; tau >= 0 s.
void DelaySamples(const double* z, size_t n, double tau, double dt, size_t begin, size_t end, double* out);
std::vector<double> DelaySamples(const std::vector<double>& z, double tau, double dt);

// y = H(s) e^(-tau s) x evaluated as above (filter, then delay).
std::vector<double> SimulateChannel(const signal::TransferFunction& tf, double tau, double dt,
                                    const std::vector<double>& x);

}  // namespace cybercue::ident
