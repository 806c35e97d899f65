#pragma once
// The identifier's stages as functions of their own (src/ident/stages.cpp), in the order
// Identify() (identifier.h) runs them:
//   1. GlobalSearch   NLopt global search of a bounded box (the variable-
//                     projection space of the nonlinear parameters);
//   2. Polish         bounded BOBYQA to tight tolerances (after the search,
//                     then over all free parameters, then after each
//                     noise-model update);
//   3. EstimateArNoise  the AR(p) noise model of a residual (Yule-Walker),
//                     used to prewhiten the refit; EstimateRemnant
//                     (identifier.h) fits the remnant model to the final one;
//   4. EstimateCovariance  Cramer-Rao bound and its sandwich correction for
//                     coloured residuals, from the Jacobian at the optimum;
//   5. ComputeVafs (identifier.h) and ClipAtZero: the VAFs over the window;
//   6. ChooseNoiseModel  AR(p) or plain output error near a unit root, by the
//                     describing functions (DescribingFunctionError).
// FitArNoise iterates stage 3 with refits until the coefficients settle.
// Each works on plain vectors and matrices, so each can be tested alone.
// Offline only (allocates).
#include <complex>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "cybercue/ident/frf.h"
#include "cybercue/ident/identifier.h"

namespace cybercue::ident {

// A cost to minimise at x (x inside the search box; NLopt never leaves it).
using Objective = std::function<double(const std::vector<double>& x)>;

struct SearchBox {
  std::vector<double> lo, hi;  // same size, lo < hi
};

struct GlobalSearchOptions {
  GlobalMethod method = GlobalMethod::kMlsl;
  int max_evaluations = 1000;
  uint64_t seed = 1;  // NLopt's RNG (nlopt::srand; process-global, see identifier.h)
};

// Stage 1: the global search from the box's centre. kMlsl and kMlslLds run
// BOBYQA local searches (xtol_rel 1e-4, ftol_rel 1e-7, 400 evaluations
// each); kCrs2 stops at ftol_rel 1e-9. Returns the best point found,
// clamped into the box.
std::vector<double> GlobalSearch(const Objective& f, const SearchBox& box, const GlobalSearchOptions& options);

// Stage 2: a bounded BOBYQA from x with initial steps `step`, xtol_rel 1e-9,
// ftol_rel 1e-13, at most max_evaluations cost evaluations. x is clamped
// into the box first (NLopt refuses a start outside it, and BOBYQA can return
// a point a rounding error outside, which the next polish starts from).
// Returns the best point found (a round-off-limited stop keeps it), clamped
// into the box.
std::vector<double> Polish(const Objective& f, const SearchBox& box, std::vector<double> x,
                           const std::vector<double>& step, int max_evaluations);

// Stage 3: AR(p) coefficients a_1..a_p of a residual r (Yule-Walker on the
// raw lag products sum_k r[k] r[k+l], no mean removed), so that
// r[k] - sum_i a_i r[k-i] is closest to white. order >= 1, r.size() > order.
std::vector<double> EstimateArNoise(const std::vector<double>& residual, int order);

// Stage 3 iterated (Options::noise_ar_order > 0): AR(order) from the
// unwhitened residual of the current fit, prewhitening by it, a refit, until
// no coefficient changes by more than 1e-5 (at most 4 rounds; a fixed point,
// so the result does not depend on which white-noise optimum the search
// started from). order is capped at 10; order <= 0 returns {} (white) and
// calls nothing. Returns the coefficients and leaves the evaluator whitened
// by them.
struct ArRefit {
  std::function<std::vector<double>()> residual;              // unwhitened, at the current fit
  std::function<void(const std::vector<double>& ar)> whiten;  // prewhiten the evaluator by ar
  std::function<void(int round)> refit;                       // polish under the current whitening
};
std::vector<double> FitArNoise(int order, const ArRefit& fit);

// Stage 4: parameter covariance of a least-squares fit whose Jacobian (model
// output per parameter, rows = samples) at the optimum is J and residual r:
//   white    = sigma^2 (J'J)^-1                     (Cramer-Rao bound, white residual)
//   sandwich = (J'J)^-1 S (J'J)^-1,  S = sum_{|l| <= L} w_l gamma_l J_{+l}' J   (Bartlett
//              weights w_l = 1 - |l|/(L+1), gamma_l the residual autocovariance)
// with L = 3 l0, l0 the first lag where gamma_l < 2/sqrt(N) gamma_0 (at most
// min(400, N/8)). valid is false when J'J is singular.
struct Covariance {
  Eigen::MatrixXd white, sandwich;
  int hac_lag = 0;  // L
  bool valid = false;
};
Covariance EstimateCovariance(const Eigen::MatrixXd& J, const std::vector<double>& residual, double residual_variance);

// Stage 5 (with ComputeVafs): every VAF clipped at 0 % from below.
Vaf ClipAtZero(const Vaf& v);

// A model's frequency response at omega (rad/s).
using Response = std::function<std::complex<double>(double omega)>;
// Median over the forcing frequencies of |H_model - H_frf|/|H_frf| for Hpv
// and, when hpm is set, Hpm (points where the estimate is not finite or zero
// are skipped); NaN without any point.
double DescribingFunctionError(const std::vector<FrfPoint>& pts, const Response& hpv, const Response& hpm);

// A fit's summary as NoiseModelChoice::alternative (with the structure's
// names and values when the fit has a structure).
FitSummary Summarize(const Result& r);

// Stage 6: the noise model chosen, by the rule of NoiseModelChoice
// (identifier.h). ar: the AR fit's coefficients (empty: order 0, white).
// evaluate(white, res) evaluates the fit under ar (white false) or the plain
// output-error fit (white true) into *res; df_error(pts, fit, white) is the
// median describing-function error (DescribingFunctionError) of that fit,
// evaluated as `fit`. Writes res->noise_model and,
// when output error is chosen, that fit into *res.
struct NoiseModelFits {
  std::function<void(bool white, Result* res)> evaluate;
  std::function<double(const std::vector<FrfPoint>& pts, const Result& fit, bool white)> df_error;
};
void ChooseNoiseModel(const std::vector<double>& ar, const Data& data, const Options& o, const NoiseModelFits& fits,
                      Result* res);

}  // namespace cybercue::ident
