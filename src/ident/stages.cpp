// The identifier's stages (ident/stages.h): the global search, the local
// polish, the AR noise model, the covariance and the VAF clip, as free
// functions over an objective and a box, shared by the seed model's fit
// (identifier.cpp) and a pilot-model structure's (structure_fit.cpp).
#include "cybercue/ident/stages.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <Eigen/Dense>
#include <nlopt.hpp>

namespace cybercue::ident {
namespace {

// NLopt calls an Objective through this trampoline (no gradients: the
// searches are derivative-free).
double CallObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  (void)grad;
  return (*static_cast<const Objective*>(data))(x);
}

// x clamped into the box, coordinate by coordinate. NLopt refuses a start
// outside its bounds (std::invalid_argument "bounds i fail lo <= x <= hi"),
// and BOBYQA can return a point a rounding error outside them (it works
// relative to a shifted origin), so every start is clamped before a search
// and every result after it: one such point aborted a whole batch.
void ClampIntoBox(const SearchBox& box, std::vector<double>* x) {
  for (size_t i = 0; i < x->size(); ++i) (*x)[i] = std::clamp((*x)[i], box.lo[i], box.hi[i]);
}

double RunOpt(nlopt::opt& o, std::vector<double>& x) {
  double f = 0.0;
  try {
    o.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // x is still the best point found.
  } catch (const nlopt::forced_stop&) {
  }
  return o.last_optimum_value();
}

}  // namespace

std::vector<double> GlobalSearch(const Objective& f, const SearchBox& box, const GlobalSearchOptions& go) {
  const unsigned n = static_cast<unsigned>(box.lo.size());
  nlopt::srand(go.seed);
  const nlopt::algorithm alg = go.method == GlobalMethod::kMlslLds ? nlopt::G_MLSL_LDS
                               : go.method == GlobalMethod::kMlsl  ? nlopt::G_MLSL
                                                                   : nlopt::GN_CRS2_LM;
  nlopt::opt glob(alg, n);
  nlopt::opt loc(nlopt::LN_BOBYQA, n);
  loc.set_xtol_rel(1e-4);
  loc.set_ftol_rel(1e-7);
  loc.set_maxeval(400);
  if (go.method != GlobalMethod::kCrs2)
    glob.set_local_optimizer(loc);
  else
    glob.set_ftol_rel(1e-9);
  glob.set_lower_bounds(box.lo);
  glob.set_upper_bounds(box.hi);
  glob.set_min_objective(CallObjective, const_cast<Objective*>(&f));
  glob.set_maxeval(go.max_evaluations);
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x[i] = 0.5 * (box.lo[i] + box.hi[i]);
  ClampIntoBox(box, &x);
  RunOpt(glob, x);
  ClampIntoBox(box, &x);
  return x;
}

std::vector<double> Polish(const Objective& f, const SearchBox& box, std::vector<double> x,
                           const std::vector<double>& step, int max_evaluations) {
  nlopt::opt loc(nlopt::LN_BOBYQA, static_cast<unsigned>(x.size()));
  loc.set_lower_bounds(box.lo);
  loc.set_upper_bounds(box.hi);
  loc.set_min_objective(CallObjective, const_cast<Objective*>(&f));
  loc.set_xtol_rel(1e-9);
  loc.set_ftol_rel(1e-13);
  loc.set_maxeval(max_evaluations);
  loc.set_initial_step(step);
  ClampIntoBox(box, &x);
  RunOpt(loc, x);
  ClampIntoBox(box, &x);
  return x;
}

std::vector<double> EstimateArNoise(const std::vector<double>& rr, int q) {
  std::vector<double> g(static_cast<size_t>(q) + 1, 0.0);
  for (int l = 0; l <= q; ++l)
    for (size_t k = 0; k + static_cast<size_t>(l) < rr.size(); ++k) g[static_cast<size_t>(l)] += rr[k] * rr[k + l];
  Eigen::MatrixXd R(q, q);
  Eigen::VectorXd rhs(q);
  for (int i = 0; i < q; ++i) {
    rhs(i) = g[static_cast<size_t>(i) + 1];
    for (int j = 0; j < q; ++j) R(i, j) = g[static_cast<size_t>(std::abs(i - j))];
  }
  const Eigen::VectorXd an = R.ldlt().solve(rhs);
  return std::vector<double>(an.data(), an.data() + q);
}

Covariance EstimateCovariance(const Eigen::MatrixXd& J, const std::vector<double>& resid, double residual_variance) {
  Covariance c;
  const size_t nw = resid.size();
  const double N = static_cast<double>(nw);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  if (!lu.isInvertible()) return c;
  const Eigen::MatrixXd inv = lu.inverse();
  c.white = residual_variance * inv;
  // Residual autocovariance and the lag window.
  const int lmax = static_cast<int>(std::min<size_t>(400, nw / 8));
  std::vector<double> gam(static_cast<size_t>(lmax) + 1, 0.0);
  for (int l = 0; l <= lmax; ++l) {
    double acc = 0.0;
    for (size_t k = 0; k + static_cast<size_t>(l) < nw; ++k) acc += resid[k] * resid[k + l];
    gam[static_cast<size_t>(l)] = acc / N;
  }
  const double thr = 2.0 / std::sqrt(N);
  int l0 = lmax;
  for (int l = 1; l <= lmax; ++l)
    if (gam[static_cast<size_t>(l)] < thr * gam[0]) {
      l0 = l;
      break;
    }
  const int L = std::clamp(3 * l0, 1, lmax);
  c.hac_lag = L;
  Eigen::MatrixXd S = gam[0] * JtJ;
  for (int l = 1; l <= L; ++l) {
    const double wgt = (1.0 - static_cast<double>(l) / (L + 1)) * gam[static_cast<size_t>(l)];
    const long m = static_cast<long>(nw) - l;
    const Eigen::MatrixXd Ml = J.topRows(m).transpose() * J.bottomRows(m);
    S += wgt * (Ml + Ml.transpose());
  }
  c.sandwich = inv * S * inv;
  c.valid = true;
  return c;
}

Vaf ClipAtZero(const Vaf& v) {
  Vaf c;
  c.total = std::max(0.0, v.total);
  c.visual = std::max(0.0, v.visual);
  c.motion = std::max(0.0, v.motion);
  c.visual_partial = std::max(0.0, v.visual_partial);
  c.motion_partial = std::max(0.0, v.motion_partial);
  return c;
}

}  // namespace cybercue::ident
