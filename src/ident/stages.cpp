// The identifier's stages (ident/stages.h): the global search, the local
// polish, the AR noise model, the covariance, the VAF clip and the noise
// model's choice, as free
// functions over an objective and a box, shared by the seed model's fit
// (identifier.cpp) and a pilot-model structure's (structure_fit.cpp).
#include "cybercue/ident/stages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlopt.hpp>

#include "cybercue/error.h"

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

std::vector<double> FitArNoise(int order, const ArRefit& fit) {
  std::vector<double> ar;
  if (order <= 0) return ar;
  const int q = std::min(order, 10);
  for (int round = 0; round < 4; ++round) {
    fit.whiten({});
    const std::vector<double> next = EstimateArNoise(fit.residual(), q);
    double change = 0.0;
    for (size_t i = 0; i < next.size(); ++i) change = std::max(change, std::abs(next[i] - (ar.empty() ? 0.0 : ar[i])));
    ar = next;
    fit.whiten(ar);
    if (round > 0 && change < 1e-5) break;
    fit.refit(round);
  }
  return ar;
}

double DescribingFunctionError(const std::vector<FrfPoint>& pts, const Response& hpv, const Response& hpm) {
  std::vector<double> err;
  auto add = [&](std::complex<double> est, std::complex<double> model) {
    if (std::isfinite(est.real()) && std::isfinite(est.imag()) && std::abs(est) > 0.0)
      err.push_back(std::abs(model - est) / std::abs(est));
  };
  for (const FrfPoint& q : pts) {
    add(q.hpv, hpv(q.omega));
    if (hpm) add(q.hpm, hpm(q.omega));
  }
  if (err.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(err.begin(), err.end());
  const size_t m = err.size() / 2;
  return err.size() % 2 ? err[m] : 0.5 * (err[m - 1] + err[m]);
}

FitSummary Summarize(const Result& r) {
  FitSummary s;
  s.params = r.params;
  s.std_errors = r.std_errors;
  s.vaf_unclipped = r.vaf_unclipped;
  s.residual_variance = r.residual_variance;
  s.log_likelihood = r.log_likelihood;
  s.aic = r.aic;
  s.bic = r.bic;
  s.noise_ar = r.noise_ar;
  if (r.structure) {
    s.names = r.structure->model.Names();
    s.values = r.structure->values;
    s.value_std_errors = r.structure->std_errors;
  }
  return s;
}

namespace {

std::string Pct(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", v);
  return buf;
}

// Near a unit root: plain output error as well, and the one closer to the
// describing functions at the forcing frequencies.
void ChooseNearUnitRoot(const Data& data, const Options& o, const NoiseModelFits& fits, NoiseModelChoice* nm,
                        Result* res) {
  Result white = *res;
  fits.evaluate(false, res);
  fits.evaluate(true, &white);
  std::string check;
  try {
    const std::vector<FrfPoint> pts = EstimateFrf(data, o.target_omega, o.disturbance_omega);
    nm->df_error_ar = fits.df_error(pts, *res, false);
    nm->df_error_output_error = fits.df_error(pts, white, true);
  } catch (const InputError& e) {
    check = std::string("no describing function to compare with (") + e.what() + ")";
  }
  const bool compared = std::isfinite(nm->df_error_ar) && std::isfinite(nm->df_error_output_error);
  if (!compared && check.empty()) check = "no describing function to compare with";
  const bool keep_ar = !(compared && nm->df_error_output_error < nm->df_error_ar);
  const std::string va = Pct(res->vaf_unclipped.total), vw = Pct(white.vaf_unclipped.total);
  char buf[600];
  if (compared)
    std::snprintf(buf, sizeof buf,
                  "AR(%zu) largest root %.4f >= %.4f (a remnant pole slower than %g s, near a unit root): "
                  "plain output error fitted too; median describing-function error at the forcing "
                  "frequencies %.3g (AR) vs %.3g (output error), total VAF %s vs %s; chosen: %s (the smaller "
                  "describing-function error)",
                  nm->ar.size(), nm->largest_root, nm->unit_root_threshold, kUnitRootTimeConstant, nm->df_error_ar,
                  nm->df_error_output_error, va.c_str(), vw.c_str(), keep_ar ? "AR" : "output error");
  else
    std::snprintf(buf, sizeof buf,
                  "AR(%zu) largest root %.4f >= %.4f (a remnant pole slower than %g s, near a unit root): "
                  "plain output error fitted too; total VAF %s (AR) vs %s (output error); %s, so the AR "
                  "fit (maximum likelihood) is kept",
                  nm->ar.size(), nm->largest_root, nm->unit_root_threshold, kUnitRootTimeConstant, va.c_str(),
                  vw.c_str(), check.c_str());
  nm->reason = buf;
  if (keep_ar) {
    nm->chosen = "ar";
    nm->alternative = Summarize(white);
  } else {
    nm->chosen = "output_error";
    nm->alternative = Summarize(*res);
    *res = white;
  }
}

}  // namespace

void ChooseNoiseModel(const std::vector<double>& ar, const Data& data, const Options& o, const NoiseModelFits& fits,
                      Result* res) {
  NoiseModelChoice nm;
  nm.order = o.noise_ar_order;
  nm.ar = ar;
  nm.largest_root = LargestArRoot(ar);
  nm.unit_root_threshold = std::exp(-data.dt / kUnitRootTimeConstant);
  nm.unit_root = !ar.empty() && nm.largest_root >= nm.unit_root_threshold;
  if (ar.empty()) {
    fits.evaluate(false, res);
    nm.chosen = "output_error";
    nm.reason = "noise model order 0: white residual (plain output error)";
  } else if (!nm.unit_root) {
    fits.evaluate(false, res);
    nm.chosen = "ar";
    char buf[160];
    std::snprintf(buf, sizeof buf, "AR(%zu) largest root %.4f < %.4f (no unit root): prewhitened ML", ar.size(),
                  nm.largest_root, nm.unit_root_threshold);
    nm.reason = buf;
  } else {
    ChooseNearUnitRoot(data, o, fits, &nm, res);
  }
  res->noise_model = nm;
}

}  // namespace cybercue::ident
