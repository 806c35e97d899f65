#include "cybercue/ident/identifier.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <nlopt.hpp>

#include "cybercue/error.h"
#include "cybercue/ident/channel.h"

namespace cybercue::ident {
namespace {

constexpr double kCanalTimeConstant = 5.9;  // s, slow pole of Hsc (seed Fig. 4)
constexpr double kSettlingForEstimate = 3.0;  // s, before the window, kEstimate mode

std::string Num(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// ---------------------------------------------------------------------------
// Regressors of the model for theta = (tau_v, tau_m, omega_nm, zeta_nm):
//   r1 = Hnm e^(-tau_v s) e,  r2 = s Hnm e^(-tau_v s) e,
//   r3 = -s^2 Hnm e^(-tau_m s) (Hsc phi_w),
//   r4 = -s^2 Hnm e^(-tau_m s) g,  g = exp(-(t - t0)/5.9)   (canal initial state)
// so that u_hat = K_v r1 + K_v T_L r2 + K_m r3 + alpha r4. Hsc phi_w is
// computed once; each evaluation runs two 2-state filters over the run and
// interpolates the delays over the window only.
class Evaluator {
 public:
  Evaluator(const Data& d, bool motion, bool canal)
      : d_(d), motion_(motion), canal_(canal && motion) {
    n_ = d.e.size();
    wb_ = d.window_begin;
    nw_ = n_ - wb_;
    if (motion_) {
      wsc_ = FilterCubicHold(pilot::SemicircularCanalTf(), d.dt, d.phi_w);
      if (canal_) {
        g_.resize(n_);
        for (size_t k = 0; k < n_; ++k)
          g_[k] = std::exp(-static_cast<double>(k) * d.dt / kCanalTimeConstant);
      }
    }
    s1_.resize(n_);
    s2_.resize(n_);
    m_.resize(n_);
    p_ = 2 + (motion_ ? 1 : 0) + (canal_ ? 1 : 0);
    cols_.assign(static_cast<size_t>(p_), std::vector<double>(nw_));
    uw_.assign(d.u.begin() + static_cast<long>(wb_), d.u.end());
    uu_ = 0.0;
    double mean = 0.0;
    for (double v : uw_) mean += v;
    mean /= static_cast<double>(nw_);
    for (double v : uw_) uu_ += v * v;
    var_u_ = 0.0;
    for (double v : uw_) var_u_ += (v - mean) * (v - mean);
    var_u_ /= static_cast<double>(nw_);
  }

  // Prewhitening by A(q) = 1 - sum a_i q^-i of columns and u (empty: off).
  void SetWhitening(const std::vector<double>& a) {
    ar_ = a;
    const size_t q = ar_.size();
    uw_.resize(nw_);
    for (size_t k = 0; k < nw_; ++k) {
      double v = d_.u[wb_ + k];
      for (size_t i = 1; i <= q; ++i) v -= ar_[i - 1] * d_.u[wb_ + k - i];
      uw_[k] = v;
    }
    uu_ = 0.0;
    for (double v : uw_) uu_ += v * v;
    tmp_.resize(nw_ + q);
  }

  int p() const { return p_; }
  size_t nw() const { return nw_; }
  double uu() const { return uu_; }
  double var_u() const { return var_u_; }
  const std::vector<double>& uw() const { return uw_; }
  const std::vector<double>& col(int i) const { return cols_[static_cast<size_t>(i)]; }
  bool motion() const { return motion_; }
  bool canal() const { return canal_; }
  long evaluations() const { return evaluations_; }

  // Fills the regressor columns over the window.
  void Compute(double tau_v, double tau_m, double w, double z) {
    ++evaluations_;
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -w * w, -2.0 * z * w;
    Eigen::Vector2d B(0.0, w * w);
    const auto disc = DiscretizeCubicHold(A, B, d_.dt);
    Filter(disc, d_.e.data());
    Column(s1_, tau_v, 0);
    Column(s2_, tau_v, 1);
    if (motion_) {
      MotionOutput(disc, wsc_.data(), w, z);
      Column(m_, tau_m, 2);
      if (canal_) {
        MotionOutput(disc, g_.data(), w, z);
        Column(m_, tau_m, 3);
      }
    }
  }

  void Column(const std::vector<double>& z, double tau, int c) {
    double* out = cols_[static_cast<size_t>(c)].data();
    if (ar_.empty()) {
      DelaySamples(z.data(), n_, tau, d_.dt, wb_, n_, out);
      return;
    }
    const size_t q = ar_.size();
    DelaySamples(z.data(), n_, tau, d_.dt, wb_ - q, n_, tmp_.data());
    for (size_t k = 0; k < nw_; ++k) {
      double v = tmp_[k + q];
      for (size_t i = 1; i <= q; ++i) v -= ar_[i - 1] * tmp_[k + q - i];
      out[k] = v;
    }
  }

  // The same columns over the whole run (for SimulateModel).
  void ComputeFull(double tau_v, double tau_m, double w, double z, std::vector<double>* r1,
                   std::vector<double>* r2, std::vector<double>* r3) {
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -w * w, -2.0 * z * w;
    Eigen::Vector2d B(0.0, w * w);
    const auto disc = DiscretizeCubicHold(A, B, d_.dt);
    Filter(disc, d_.e.data());
    r1->resize(n_);
    r2->resize(n_);
    DelaySamples(s1_.data(), n_, tau_v, d_.dt, 0, n_, r1->data());
    DelaySamples(s2_.data(), n_, tau_v, d_.dt, 0, n_, r2->data());
    r3->assign(n_, 0.0);
    if (motion_) {
      MotionOutput(disc, wsc_.data(), w, z);
      DelaySamples(m_.data(), n_, tau_m, d_.dt, 0, n_, r3->data());
    }
  }

  // Variable projection: least-squares linear coefficients for the current
  // columns (theta out, size p) and the residual sum of squares.
  double Project(double* theta) const {
    Eigen::MatrixXd G(p_, p_);
    Eigen::VectorXd g(p_);
    if (p_ == 3) {
      // Fused single pass (the common multimodal case).
      const double* c0 = cols_[0].data();
      const double* c1 = cols_[1].data();
      const double* c2 = cols_[2].data();
      const double* u = uw_.data();
      double s00 = 0, s01 = 0, s02 = 0, s11 = 0, s12 = 0, s22 = 0, g0 = 0, g1 = 0, g2 = 0;
      for (size_t k = 0; k < nw_; ++k) {
        const double a = c0[k], b = c1[k], c = c2[k], y = u[k];
        s00 += a * a; s01 += a * b; s02 += a * c; s11 += b * b; s12 += b * c; s22 += c * c;
        g0 += a * y; g1 += b * y; g2 += c * y;
      }
      G << s00, s01, s02, s01, s11, s12, s02, s12, s22;
      g << g0, g1, g2;
    } else {
      for (int i = 0; i < p_; ++i) {
        const double* ci = cols_[static_cast<size_t>(i)].data();
        double acc = 0.0;
        for (size_t k = 0; k < nw_; ++k) acc += ci[k] * uw_[k];
        g(i) = acc;
        for (int j = 0; j <= i; ++j) {
          const double* cj = cols_[static_cast<size_t>(j)].data();
          double a = 0.0;
          for (size_t k = 0; k < nw_; ++k) a += ci[k] * cj[k];
          G(i, j) = G(j, i) = a;
        }
      }
    }
    // Column scaling for conditioning.
    Eigen::VectorXd sc(p_);
    for (int i = 0; i < p_; ++i) sc(i) = G(i, i) > 0 ? 1.0 / std::sqrt(G(i, i)) : 1.0;
    const Eigen::MatrixXd Gs = sc.asDiagonal() * G * sc.asDiagonal();
    const Eigen::VectorXd gs = sc.asDiagonal() * g;
    // Physical signs: K_v T_L >= 0 (column 1) and K_m >= 0 (column 2). An
    // unconstrained solution that violates them is re-solved with the
    // offending coefficients fixed at 0 (a small active-set loop), so the
    // projected cost is that of the constrained problem.
    std::vector<bool> fixed(static_cast<size_t>(p_), false);
    Eigen::VectorXd th = Eigen::VectorXd::Zero(p_);
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<int> fr;
      for (int i = 0; i < p_; ++i)
        if (!fixed[static_cast<size_t>(i)]) fr.push_back(i);
      const int m = static_cast<int>(fr.size());
      Eigen::MatrixXd A(m, m);
      Eigen::VectorXd b(m);
      for (int i = 0; i < m; ++i) {
        b(i) = gs(fr[i]);
        for (int j = 0; j < m; ++j) A(i, j) = Gs(fr[i], fr[j]);
      }
      const Eigen::VectorXd y = A.ldlt().solve(b);
      th.setZero();
      for (int i = 0; i < m; ++i) th(fr[i]) = y(i) * sc(fr[i]);
      int worst = -1;
      for (int i : {1, 2}) {
        if (i >= p_ || (i == 2 && !motion_)) continue;
        if (th(i) < 0.0 && (worst < 0 || th(i) * std::sqrt(G(i, i)) < th(worst) * std::sqrt(G(worst, worst))))
          worst = i;
      }
      if (worst < 0) break;
      fixed[static_cast<size_t>(worst)] = true;
    }
    for (int i = 0; i < p_; ++i) theta[i] = th(i);
    // RSS = u'u - 2 th'g + th'G th (th is not the unconstrained solution).
    double rss = uu_ - 2.0 * th.dot(g) + th.dot(G * th);
    if (!std::isfinite(rss)) return uu_;
    return std::max(rss, 0.0);
  }

  // Residual for given linear coefficients (p of them) into res.
  double Residual(const double* theta, std::vector<double>* res) const {
    res->resize(nw_);
    double rss = 0.0;
    for (size_t k = 0; k < nw_; ++k) {
      double y = 0.0;
      for (int i = 0; i < p_; ++i) y += theta[i] * cols_[static_cast<size_t>(i)][k];
      const double r = uw_[k] - y;
      (*res)[k] = r;
      rss += r * r;
    }
    return rss;
  }

  // RSS for fixed linear coefficients of the first 3 columns (or 2); the canal
  // nuisance coefficient, if any, is projected out. theta[p-1] gets alpha.
  double RssFixed(double* theta) const {
    const int q = canal_ ? p_ - 1 : p_;
    if (canal_) {
      const auto& c = cols_[static_cast<size_t>(q)];
      double num = 0.0, den = 0.0;
      for (size_t k = 0; k < nw_; ++k) {
        double y = 0.0;
        for (int i = 0; i < q; ++i) y += theta[i] * cols_[static_cast<size_t>(i)][k];
        num += c[k] * (uw_[k] - y);
        den += c[k] * c[k];
      }
      theta[q] = den > 0 ? num / den : 0.0;
    }
    double rss = 0.0;
    for (size_t k = 0; k < nw_; ++k) {
      double y = 0.0;
      for (int i = 0; i < p_; ++i) y += theta[i] * cols_[static_cast<size_t>(i)][k];
      const double r = uw_[k] - y;
      rss += r * r;
    }
    return rss;
  }

 private:
  void Filter(const CubicHoldDiscretization& d, const double* x) {
    const double p00 = d.Phi(0, 0), p01 = d.Phi(0, 1), p10 = d.Phi(1, 0), p11 = d.Phi(1, 1);
    const Eigen::MatrixXd& Wi = d.W[1];
    const double a0 = Wi(0, 0), a1 = Wi(0, 1), a2 = Wi(0, 2), a3 = Wi(0, 3);
    const double b0 = Wi(1, 0), b1 = Wi(1, 1), b2 = Wi(1, 2), b3 = Wi(1, 3);
    double x1 = 0.0, x2 = 0.0;
    s1_[0] = 0.0;
    s2_[0] = 0.0;
    // First interval: start stencil.
    {
      const Eigen::Vector4d st(x[0], x[1], x[2], x[3]);
      const Eigen::Vector2d u = d.W[0] * st;
      x1 = u(0);
      x2 = u(1);
      s1_[1] = x1;
      s2_[1] = x2;
    }
    for (size_t k = 1; k + 2 < n_; ++k) {
      const double in = a0 * x[k - 1] + a1 * x[k] + a2 * x[k + 1] + a3 * x[k + 2];
      const double in2 = b0 * x[k - 1] + b1 * x[k] + b2 * x[k + 1] + b3 * x[k + 2];
      const double y1 = p00 * x1 + p01 * x2 + in;
      const double y2 = p10 * x1 + p11 * x2 + in2;
      x1 = y1;
      x2 = y2;
      s1_[k + 1] = x1;
      s2_[k + 1] = x2;
    }
    {
      const size_t k = n_ - 2;
      const Eigen::Vector4d st(x[k - 2], x[k - 1], x[k], x[k + 1]);
      const Eigen::Vector2d u = d.W[2] * st;
      const double y1 = p00 * x1 + p01 * x2 + u(0);
      const double y2 = p10 * x1 + p11 * x2 + u(1);
      s1_[k + 1] = y1;
      s2_[k + 1] = y2;
    }
  }

  // m = -s^2 Hnm x = -(-w^2 x1 - 2 z w x2 + w^2 x): the motion channel enters
  // u_hat with a minus sign, so its coefficient is +K_m.
  void MotionOutput(const CubicHoldDiscretization& d, const double* x, double w, double z) {
    Filter(d, x);
    const double c1 = w * w, c2 = 2.0 * z * w, dd = -w * w;
    for (size_t k = 0; k < n_; ++k) m_[k] = c1 * s1_[k] + c2 * s2_[k] + dd * x[k];
  }

  const Data& d_;
  bool motion_, canal_;
  size_t n_ = 0, wb_ = 0, nw_ = 0;
  int p_ = 2;
  std::vector<double> wsc_, g_, s1_, s2_, m_, uw_, ar_, tmp_;
  std::vector<std::vector<double>> cols_;
  double uu_ = 0.0, var_u_ = 0.0;
  long evaluations_ = 0;
};

// Nonlinear parameter vector layout for the searches.
struct Layout {
  bool motion;
  // VP space: [tau_v, (tau_m), omega, zeta]
  int nvp() const { return motion ? 4 : 3; }
  // Full space: [K_v, T_L, tau_v, (K_m, tau_m), omega, zeta]
  int nfull() const { return motion ? 7 : 5; }
  std::vector<int> full_index() const {
    if (motion) return {kKv, kTL, kTauV, kKm, kTauM, kOmegaNm, kZetaNm};
    return {kKv, kTL, kTauV, kOmegaNm, kZetaNm};
  }
  std::vector<int> vp_index() const {
    if (motion) return {kTauV, kTauM, kOmegaNm, kZetaNm};
    return {kTauV, kOmegaNm, kZetaNm};
  }
};

struct VpContext {
  Evaluator* ev;
  Layout lay;
  double scale;  // 1/uu
  double theta[4];
};

double VpObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  (void)grad;
  auto* c = static_cast<VpContext*>(data);
  if (c->lay.motion)
    c->ev->Compute(x[0], x[1], x[2], x[3]);
  else
    c->ev->Compute(x[0], 0.0, x[1], x[2]);
  return c->ev->Project(c->theta) * c->scale;
}

struct FullContext {
  Evaluator* ev;
  Layout lay;
  double scale;
  double theta[4];
};

// x = full-space vector; fills theta (linear coefficients) from it.
void ComputeFull(FullContext* c, const std::vector<double>& x) {
  if (c->lay.motion) {
    c->ev->Compute(x[2], x[4], x[5], x[6]);
    c->theta[0] = x[0];
    c->theta[1] = x[0] * x[1];
    c->theta[2] = x[3];
  } else {
    c->ev->Compute(x[2], 0.0, x[3], x[4]);
    c->theta[0] = x[0];
    c->theta[1] = x[0] * x[1];
  }
}

double FullObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  (void)grad;
  auto* c = static_cast<FullContext*>(data);
  ComputeFull(c, x);
  return c->ev->RssFixed(c->theta) * c->scale;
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

// A bounded BOBYQA polish to tight tolerances from x with the given initial
// steps: the local stage of every search below.
void Polish(nlopt::vfunc f, void* data, const std::vector<double>& lo, const std::vector<double>& hi,
            const std::vector<double>& step, int maxeval, std::vector<double>& x) {
  nlopt::opt loc(nlopt::LN_BOBYQA, static_cast<unsigned>(x.size()));
  loc.set_lower_bounds(lo);
  loc.set_upper_bounds(hi);
  loc.set_min_objective(f, data);
  loc.set_xtol_rel(1e-9);
  loc.set_ftol_rel(1e-13);
  loc.set_maxeval(maxeval);
  loc.set_initial_step(step);
  RunOpt(loc, x);
}

}  // namespace

std::string ToString(ModelKind k) {
  switch (k) {
    case ModelKind::kAuto: return "auto";
    case ModelKind::kMultimodal: return "multimodal";
    case ModelKind::kVisual: return "visual";
  }
  return "?";
}

ModelKind ParseModelKind(const std::string& s) {
  if (s == "multimodal") return ModelKind::kMultimodal;
  if (s == "visual") return ModelKind::kVisual;
  if (s == "auto") return ModelKind::kAuto;
  throw InputError("--model: unknown model '" + s + "' (expected multimodal or visual)");
}

namespace {
// Variance of x - y (y may be null: of x), about its mean.
double VarDiff(const std::vector<double>& x, const std::vector<double>* y) {
  const size_t n = x.size();
  double m = 0.0;
  for (size_t k = 0; k < n; ++k) m += x[k] - (y ? (*y)[k] : 0.0);
  m /= static_cast<double>(n);
  double v = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double r = x[k] - (y ? (*y)[k] : 0.0) - m;
    v += r * r;
  }
  return v / static_cast<double>(n);
}
double OneMinusRatio(double num, double den) { return den > 0.0 ? (1.0 - num / den) * 100.0 : 0.0; }
}  // namespace

RemnantEstimate EstimateRemnant(const std::vector<double>& r, double dt, double var_u, int runs) {
  RemnantEstimate est;
  const size_t n = r.size();
  if (n < 3 || !(dt > 0.0)) return est;
  double m = 0.0;
  for (double v : r) m += v;
  m /= static_cast<double>(n);
  double s01 = 0.0, s00 = 0.0;
  for (size_t k = 1; k < n; ++k) {
    s01 += (r[k] - m) * (r[k - 1] - m);
    s00 += (r[k - 1] - m) * (r[k - 1] - m);
  }
  if (!(s00 > 0.0)) return est;
  const double a = s01 / s00;
  if (!(a > 0.0 && a < 1.0)) return est;  // no first-order lag to fit
  double se2 = 0.0;
  for (size_t k = 1; k < n; ++k) {
    const double e = (r[k] - m) - a * (r[k - 1] - m);
    se2 += e * e;
  }
  const double N = static_cast<double>(n - 1);
  se2 /= N;
  const double la = std::log(a);
  est.T_n = -dt / la;
  est.variance = se2 / (1.0 - a * a);
  est.K_n = std::sqrt(est.variance * 2.0 * est.T_n);
  // Delta method: d T/d a = dt/(a ln^2 a); ln K = (ln s2 - ln(1 - a^2) + ln(2 T))/2.
  const double var_a = (1.0 - a * a) / N, var_ls2 = 2.0 / N;
  const double dT = dt / (a * la * la);
  const double dlnK_da = a / (1.0 - a * a) + 0.5 * dT / est.T_n;
  est.se_T_n = std::abs(dT) * std::sqrt(var_a);
  est.se_K_n = est.K_n * std::sqrt(0.25 * var_ls2 + dlnK_da * dlnK_da * var_a);
  est.K_n_single_run = est.K_n * std::sqrt(static_cast<double>(std::max(runs, 1)));
  // The share from the residual's sample variance over the window (the
  // model's stationary variance scatters more, by the slow pole's few
  // independent samples: ~7 % relative at T_n = 0.2 s and 81.92 s).
  est.share_of_var_u = var_u > 0.0 ? 100.0 * (s00 + (r[0] - m) * (r[0] - m)) / static_cast<double>(n) / var_u : 0.0;
  est.valid = true;
  return est;
}

Vaf ComputeVafs(const std::vector<double>& u, const std::vector<double>& visual,
                const std::vector<double>& motion) {
  Vaf v;
  if (u.empty()) return v;
  std::vector<double> total(u.size());
  for (size_t k = 0; k < u.size(); ++k) total[k] = visual[k] + motion[k];
  const double vu = VarDiff(u, nullptr), vr = VarDiff(u, &total);
  const double vrv = VarDiff(u, &visual), vrm = VarDiff(u, &motion);
  v.total = OneMinusRatio(vr, vu);
  v.visual = OneMinusRatio(vrv, vu);
  v.motion = OneMinusRatio(vrm, vu);
  // Partial: the residual left by the other channel alone that this channel
  // explains (a channel that is switched off explains 0).
  v.motion_partial = OneMinusRatio(vr, vrv);
  v.visual_partial = OneMinusRatio(vr, vrm);
  return v;
}

bool Data::motion_present() const {
  for (double v : phi_w)
    if (std::abs(v) > 1e-12) return true;
  return false;
}

double ForcingCommonPeriod(const std::vector<double>& omega) {
  double wmin = std::numeric_limits<double>::infinity();
  for (double w : omega)
    if (w > 0.0) wmin = std::min(wmin, w);
  if (!std::isfinite(wmin)) return 0.0;
  for (int k = 1; k <= 10000; ++k) {
    const double w0 = wmin / k;
    bool all = true;
    for (double w : omega) {
      const double r = w / w0;
      if (std::abs(r - std::round(r)) > 1e-6 * std::max(1.0, r)) {
        all = false;
        break;
      }
    }
    if (all) return 2.0 * std::numbers::pi / w0;
  }
  return 0.0;
}

Data PrepareData(const std::vector<RunSignals>& runs, const Options& o) {
  if (runs.empty()) throw InputError("identify: no runs given");
  Data d;
  d.runs = static_cast<int>(runs.size());
  const RunSignals& r0 = runs[0];
  for (const auto& r : runs) {
    d.files.push_back(r.name);
    const size_t n = r.t.size();
    if (r.e.size() != n || r.phi_w.size() != n || r.u.size() != n ||
        (!r.ft.empty() && r.ft.size() != n) || (!r.fd.empty() && r.fd.size() != n) ||
        (!r.phi.empty() && r.phi.size() != n))
      throw InputError(r.name + ": columns t, e, phi_w, u have different lengths");
    if (n < 4)
      throw InputError(r.name + ": too few samples: " + std::to_string(n) +
                       " rows; the window needs at least " + std::to_string(o.min_window_samples));
    auto check_finite = [&](const std::vector<double>& v, const char* col) {
      for (size_t k = 0; k < v.size(); ++k)
        if (!std::isfinite(v[k]))
          throw InputError(r.name + ": row " + std::to_string(k + 1) + " (t = " +
                           (std::isfinite(r.t[k]) ? Num(r.t[k]) : std::string("?")) +
                           " s): " + col + " is not finite (" + Num(v[k]) + ")");
    };
    check_finite(r.t, "t");
    check_finite(r.e, "e");
    check_finite(r.phi_w, "phi_w");
    check_finite(r.u, "u");
    check_finite(r.ft, "ft");
    check_finite(r.fd, "fd");
    check_finite(r.phi, "phi");
    const double dt = r.t[1] - r.t[0];
    if (!(dt > 0.0)) throw InputError(r.name + ": time is not increasing at row 2");
    for (size_t k = 1; k < n; ++k) {
      const double expect = r.t[0] + static_cast<double>(k) * dt;
      if (std::abs(r.t[k] - expect) > 1e-6 + 1e-3 * dt)
        throw InputError(r.name + ": non-uniform sampling at row " + std::to_string(k + 1) +
                         ": t = " + Num(r.t[k]) + " s, expected " + Num(expect) + " s");
    }
  }
  const size_t n = r0.t.size();
  for (size_t i = 1; i < runs.size(); ++i) {
    const auto& r = runs[i];
    if (r.t.size() != n)
      throw InputError("runs " + r0.name + " (" + std::to_string(n) + " samples) and " + r.name +
                       " (" + std::to_string(r.t.size()) +
                       " samples) have different lengths; average runs of one condition only");
    for (size_t k = 0; k < n; ++k)
      if (std::abs(r.t[k] - r0.t[k]) > 1e-6)
        throw InputError("runs " + r0.name + " and " + r.name + " have different sample times (row " +
                         std::to_string(k + 1) + ": t = " + Num(r0.t[k]) + " vs " + Num(r.t[k]) + ")");
    auto same = [&](const std::vector<double>& a, const std::vector<double>& b, const char* col) {
      if (a.empty() || b.empty()) return;
      double amp = 0.0;
      for (double v : a) amp = std::max(amp, std::abs(v));
      const double tol = 1e-6 * amp + 1e-9;
      for (size_t k = 0; k < n; ++k)
        if (std::abs(a[k] - b[k]) > tol)
          throw InputError("runs " + r0.name + " and " + r.name +
                           " have different forcing functions (" + col + " differs at t = " +
                           Num(r0.t[k]) + " s); average runs of one condition only");
    };
    same(r0.ft, r.ft, "ft");
    same(r0.fd, r.fd, "fd");
  }
  d.dt = r0.t[1] - r0.t[0];
  // Runs of different washouts must not be averaged (issue 12): Eq. (1)
  // fitted to each run's phi and phi_w.
  bool all_phi = true;
  for (const auto& r : runs) all_phi = all_phi && !r.phi.empty();
  if (all_phi) {
    for (const auto& r : runs) d.washouts.push_back(EstimateWashout(r.phi, r.phi_w, d.dt));
    CheckSameWashout(d.files, d.washouts);
  }
  d.t0 = r0.t[0];
  d.ft = r0.ft;
  d.fd = r0.fd;
  d.e.assign(n, 0.0);
  d.phi_w.assign(n, 0.0);
  d.u.assign(n, 0.0);
  for (const auto& r : runs)
    for (size_t k = 0; k < n; ++k) {
      d.e[k] += r.e[k];
      d.phi_w[k] += r.phi_w[k];
      d.u[k] += r.u[k];
    }
  const double inv = 1.0 / static_cast<double>(runs.size());
  for (size_t k = 0; k < n; ++k) {
    d.e[k] *= inv;
    d.phi_w[k] *= inv;
    d.u[k] *= inv;
  }
  if (!std::isfinite(o.window_start))
    throw InputError("--window-start: must be a finite time in s, got " + Num(o.window_start));
  if (!(o.window_start >= d.t0 - 1e-9))
    throw InputError(r0.name + ": window start " + Num(o.window_start) +
                     " s is before the first sample (t = " + Num(d.t0) + " s)");
  const double idx = std::ceil((o.window_start - d.t0) / d.dt - 1e-6);
  d.window_begin = static_cast<size_t>(std::max(0.0, idx));
  const size_t nw = d.window_begin < n ? n - d.window_begin : 0;
  // Runs that are too short (issue 12): every run has the config's length,
  // unless the window start is given explicitly and the window still spans
  // the forcing functions' common period (every forcing sine whole).
  if (o.run_ticks > 0 && static_cast<long>(n) < o.run_ticks) {
    const double wlen = static_cast<double>(nw) * d.dt;
    const bool exempt =
        o.window_start_explicit && wlen >= o.min_window_seconds - 0.5 * d.dt;
    if (!exempt) {
      if (o.window_start_explicit)
        throw InputError(r0.name + ": " + std::to_string(n) + " samples, fewer than the " +
                         std::to_string(o.run_ticks) + " of the experiment config's run, and the window from t = " +
                         Num(o.window_start) + " s is " + Num(wlen) + " s, shorter than the forcing's period of " +
                         Num(o.min_window_seconds) + " s");
      throw InputError(r0.name + ": " + std::to_string(n) + " samples, fewer than the " +
                       std::to_string(o.run_ticks) +
                       " of the experiment config's run (a truncated run?); give --window-start explicitly "
                       "to accept a shorter run whose window spans at least " +
                       Num(o.min_window_seconds) + " s");
    }
  }
  if (nw < static_cast<size_t>(o.min_window_samples))
    throw InputError(r0.name + ": too few samples: " + std::to_string(n) + " rows (t = " +
                     Num(d.t0) + " .. " + Num(r0.t.back()) + " s) leave " + std::to_string(nw) +
                     " in the window from t = " + Num(o.window_start) + " s; need at least " +
                     std::to_string(o.min_window_samples));
  return d;
}

ModelOutput SimulateModel(const Data& data, const pilot::PilotParams& p) {
  const bool motion = data.motion_present() && p.K_m != 0.0;
  Evaluator ev(data, motion, false);
  std::vector<double> r1, r2, r3;
  ev.ComputeFull(p.tau_v, p.tau_m, p.omega_nm, p.zeta_nm, &r1, &r2, &r3);
  ModelOutput out;
  const size_t n = r1.size();
  out.visual.resize(n);
  out.motion.resize(n);
  out.total.resize(n);
  for (size_t k = 0; k < n; ++k) {
    out.visual[k] = p.K_v * (r1[k] + p.T_L * r2[k]);
    out.motion[k] = p.K_m * r3[k];
    out.total[k] = out.visual[k] + out.motion[k];
  }
  return out;
}

Result Identify(const std::vector<RunSignals>& runs, const Options& options) {
  return Identify(PrepareData(runs, options), options);
}

Result Identify(const Data& data, const Options& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const bool has_motion = data.motion_present();
  ModelKind kind = o.model;
  if (kind == ModelKind::kAuto) kind = has_motion ? ModelKind::kMultimodal : ModelKind::kVisual;
  const std::string label = data.files.empty() ? std::string("identify") : data.files[0];
  if (kind == ModelKind::kMultimodal && !has_motion)
    throw InputError(label + ": phi_w is zero throughout, so the motion channel (K_m, tau_m) "
                             "cannot be identified; use --model visual");
  const bool motion = kind == ModelKind::kMultimodal;
  bool canal = false;
  if (motion) {
    InitialState is = o.initial_state;
    if (is == InitialState::kAuto)
      is = std::abs(data.t0) < 0.5 * data.dt ? InitialState::kRest : InitialState::kEstimate;
    canal = is == InitialState::kEstimate;
  }
  if ((canal || (!motion && std::abs(data.t0) >= 0.5 * data.dt)) &&
      static_cast<double>(data.window_begin) * data.dt < kSettlingForEstimate - 1e-9)
    throw InputError(label + ": the run starts at t = " + Num(data.t0) +
                     " s, not from rest at 0; the model needs at least " +
                     Num(kSettlingForEstimate) + " s of settling before the window (window start >= " +
                     Num(data.t0 + kSettlingForEstimate) + " s)");

  for (int i = 0; i < kNumParams; ++i)
    if (!(o.bounds.lo[i] < o.bounds.hi[i]))
      throw InputError(std::string("identify: empty bounds for ") + kParamNames[i]);

  Evaluator ev(data, motion, canal);
  const Layout lay{motion};
  const double scale = 1.0 / std::max(ev.uu(), 1e-300);
  nlopt::srand(o.seed);

  // ---- Stage 1: global search over theta with variable projection ----------
  const auto vpi = lay.vp_index();
  const int nvp = lay.nvp();
  std::vector<double> lo(nvp), hi(nvp), x(nvp);
  for (int i = 0; i < nvp; ++i) {
    lo[i] = o.bounds.lo[vpi[i]];
    hi[i] = o.bounds.hi[vpi[i]];
  }
  VpContext vctx{&ev, lay, scale, {0, 0, 0, 0}};
  pilot::PilotParams init = o.initial.value_or(pilot::PilotParams{});
  auto param_of = [&](const pilot::PilotParams& p, int idx) {
    switch (idx) {
      case kKv: return p.K_v;
      case kTL: return p.T_L;
      case kTauV: return p.tau_v;
      case kKm: return p.K_m;
      case kTauM: return p.tau_m;
      case kOmegaNm: return p.omega_nm;
      default: return p.zeta_nm;
    }
  };
  for (int i = 0; i < nvp; ++i) x[i] = std::clamp(param_of(init, vpi[i]), lo[i], hi[i]);

  if (o.global_search) {
    const nlopt::algorithm alg = o.global_method == GlobalMethod::kMlslLds ? nlopt::G_MLSL_LDS
                                 : o.global_method == GlobalMethod::kMlsl  ? nlopt::G_MLSL
                                                                           : nlopt::GN_CRS2_LM;
    nlopt::opt glob(alg, static_cast<unsigned>(nvp));
    nlopt::opt loc(nlopt::LN_BOBYQA, static_cast<unsigned>(nvp));
    loc.set_xtol_rel(1e-4);
    loc.set_ftol_rel(1e-7);
    loc.set_maxeval(400);
    if (o.global_method != GlobalMethod::kCrs2) glob.set_local_optimizer(loc);
    else glob.set_ftol_rel(1e-9);
    glob.set_lower_bounds(lo);
    glob.set_upper_bounds(hi);
    glob.set_min_objective(VpObjective, &vctx);
    glob.set_maxeval(o.max_global_evaluations);
    for (int i = 0; i < nvp; ++i) x[i] = 0.5 * (lo[i] + hi[i]);
    RunOpt(glob, x);
  }
  {
    std::vector<double> step(nvp);
    for (int i = 0; i < nvp; ++i) step[i] = 0.02 * (hi[i] - lo[i]);
    Polish(VpObjective, &vctx, lo, hi, step, 2000, x);
  }
  // Linear coefficients at the VP optimum.
  VpObjective(x, x, &vctx);  // grad unused; refreshes columns and theta
  // ---- Stage 2: polish all parameters within their bounds -------------------
  const auto fi = lay.full_index();
  const int nf = lay.nfull();
  std::vector<double> flo(nf), fhi(nf), xf(nf);
  for (int i = 0; i < nf; ++i) {
    flo[i] = o.bounds.lo[fi[i]];
    fhi[i] = o.bounds.hi[fi[i]];
  }
  {
    const double a = vctx.theta[0], b = vctx.theta[1];
    const double kv = a;
    const double tl = std::abs(a) > 1e-300 ? b / a : 0.0;
    if (motion) {
      xf = {kv, tl, x[0], vctx.theta[2], x[1], x[2], x[3]};
    } else {
      xf = {kv, tl, x[0], x[1], x[2]};
    }
    for (int i = 0; i < nf; ++i) xf[i] = std::clamp(xf[i], flo[i], fhi[i]);
  }
  FullContext fctx{&ev, lay, scale, {0, 0, 0, 0}};
  {
    std::vector<double> step(nf);
    for (int i = 0; i < nf; ++i)
      step[i] = std::max(1e-4 * (fhi[i] - flo[i]),
                         std::min(1e-3 * std::max(std::abs(xf[i]), 1e-3), 0.1 * (fhi[i] - flo[i])));
    Polish(FullObjective, &fctx, flo, fhi, step, 3000, xf);
  }

  // ---- Optional coloured-noise ML: AR(p) prewhitening, local refit ----------
  std::vector<double> ar;
  if (o.noise_ar_order > 0) {
    // Iterated: estimate A(q) from the current fit's residual, refit, until
    // the coefficients settle (a fixed point, so the result does not depend
    // on which white-noise optimum the search started from).
    const int q = std::min(o.noise_ar_order, 10);
    for (int iter = 0; iter < 4; ++iter) {
      // Yule-Walker on the unwhitened residual at the current parameters.
      ev.SetWhitening({});
      ComputeFull(&fctx, xf);
      ev.RssFixed(fctx.theta);
      std::vector<double> rr;
      ev.Residual(fctx.theta, &rr);
      std::vector<double> g(static_cast<size_t>(q) + 1, 0.0);
      for (int l = 0; l <= q; ++l)
        for (size_t k = 0; k + static_cast<size_t>(l) < rr.size(); ++k)
          g[static_cast<size_t>(l)] += rr[k] * rr[k + l];
      Eigen::MatrixXd R(q, q);
      Eigen::VectorXd rhs(q);
      for (int i = 0; i < q; ++i) {
        rhs(i) = g[static_cast<size_t>(i) + 1];
        for (int j = 0; j < q; ++j) R(i, j) = g[static_cast<size_t>(std::abs(i - j))];
      }
      const Eigen::VectorXd an = R.ldlt().solve(rhs);
      std::vector<double> next(an.data(), an.data() + q);
      double change = 0.0;
      for (int i = 0; i < q; ++i)
        change = std::max(change, std::abs(next[static_cast<size_t>(i)] - (ar.empty() ? 0.0 : ar[static_cast<size_t>(i)])));
      ar = next;
      ev.SetWhitening(ar);
      fctx.scale = 1.0 / std::max(ev.uu(), 1e-300);
      if (iter > 0 && change < 1e-5) break;
      std::vector<double> step(nf);
      for (int i = 0; i < nf; ++i) step[i] = (iter == 0 ? 0.01 : 0.001) * (fhi[i] - flo[i]);
      Polish(FullObjective, &fctx, flo, fhi, step, 3000, xf);
    }
  }

  // ---- Final evaluation ------------------------------------------------------
  Result res;
  res.noise_ar = ar;
  res.model = kind;
  res.seed = o.seed;
  res.canal_state_estimated = canal;
  res.runs = data.runs;
  res.samples = ev.nw();
  res.window_start = data.t0 + static_cast<double>(data.window_begin) * data.dt;
  res.window_seconds = static_cast<double>(ev.nw()) * data.dt;
  res.washouts = data.washouts;
  pilot::PilotParams& P = res.params;
  P.K_v = xf[0];
  P.T_L = xf[1];
  P.tau_v = xf[2];
  if (motion) {
    P.K_m = xf[3];
    P.tau_m = xf[4];
    P.omega_nm = xf[5];
    P.zeta_nm = xf[6];
  } else {
    P.K_m = 0.0;
    P.tau_m = 0.0;
    P.omega_nm = xf[3];
    P.zeta_nm = xf[4];
  }
  ComputeFull(&fctx, xf);
  const double rss_fixed = ev.RssFixed(fctx.theta);
  (void)rss_fixed;
  std::vector<double> resid;
  const double rss = ev.Residual(fctx.theta, &resid);
  const size_t nw = ev.nw();
  const double N = static_cast<double>(nw);
  res.residual_variance = rss / N;
  res.log_likelihood =
      -0.5 * N * (std::log(2.0 * std::numbers::pi * res.residual_variance) + 1.0);
  res.num_estimated = nf + 1 + (canal ? 1 : 0) + static_cast<int>(ar.size());
  res.aic = 2.0 * res.num_estimated - 2.0 * res.log_likelihood;
  res.bic = res.num_estimated * std::log(N) - 2.0 * res.log_likelihood;

  // ---- Uncertainty: Cramer-Rao bound, sandwich-corrected --------------------
  {
    const int np = nf + (canal ? 1 : 0);
    Eigen::MatrixXd J(static_cast<long>(nw), np);
    // Linear-parameter sensitivities at the optimum.
    const double kv = xf[0], tl = xf[1];
    for (size_t k = 0; k < nw; ++k) {
      J(static_cast<long>(k), 0) = ev.col(0)[k] + tl * ev.col(1)[k];
      J(static_cast<long>(k), 1) = kv * ev.col(1)[k];
      if (motion) J(static_cast<long>(k), 3) = ev.col(2)[k];
      if (canal) J(static_cast<long>(k), np - 1) = ev.col(3)[k];
    }
    const double alpha = canal ? fctx.theta[3] : 0.0;
    auto model_out = [&](const std::vector<double>& xx, std::vector<double>* y) {
      ComputeFull(&fctx, xx);
      if (canal) fctx.theta[3] = alpha;
      y->assign(nw, 0.0);
      for (int i = 0; i < ev.p(); ++i)
        for (size_t k = 0; k < nw; ++k) (*y)[k] += fctx.theta[i] * ev.col(i)[k];
    };
    std::vector<int> nonlin = motion ? std::vector<int>{2, 4, 5, 6} : std::vector<int>{2, 3, 4};
    std::vector<double> yp, ym;
    for (int i : nonlin) {
      const double h = (i == 2 || (motion && i == 4)) ? 1e-5 : 1e-5 * std::max(std::abs(xf[i]), 0.1);
      std::vector<double> xp = xf, xm = xf;
      xp[i] += h;
      xm[i] -= h;
      model_out(xp, &yp);
      model_out(xm, &ym);
      for (size_t k = 0; k < nw; ++k) J(static_cast<long>(k), i) = (yp[k] - ym[k]) / (2.0 * h);
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
    Eigen::MatrixXd Cw, Cs;
    if (lu.isInvertible()) {
      const Eigen::MatrixXd inv = lu.inverse();
      Cw = res.residual_variance * inv;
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
      res.hac_lag = L;
      Eigen::MatrixXd S = gam[0] * JtJ;
      for (int l = 1; l <= L; ++l) {
        const double wgt = (1.0 - static_cast<double>(l) / (L + 1)) * gam[static_cast<size_t>(l)];
        const long m = static_cast<long>(nw) - l;
        const Eigen::MatrixXd Ml = J.topRows(m).transpose() * J.bottomRows(m);
        S += wgt * (Ml + Ml.transpose());
      }
      Cs = inv * S * inv;
    }
    res.std_errors.fill(std::numeric_limits<double>::quiet_NaN());
    res.std_errors_white.fill(std::numeric_limits<double>::quiet_NaN());
    if (Cw.size() > 0)
      for (int i = 0; i < nf; ++i) {
        res.std_errors_white[static_cast<size_t>(fi[i])] = std::sqrt(std::max(0.0, Cw(i, i)));
        res.std_errors[static_cast<size_t>(fi[i])] = std::sqrt(std::max(0.0, Cs(i, i)));
      }
  }

  // VAFs over the window, on the unwhitened signals.
  if (!ar.empty()) {
    ev.SetWhitening({});
    ComputeFull(&fctx, xf);
    ev.RssFixed(fctx.theta);
  }
  {
    std::vector<double> yv(nw), ym(nw, 0.0), yt(nw);
    const auto& uw = ev.uw();
    for (size_t k = 0; k < nw; ++k) {
      yv[k] = fctx.theta[0] * ev.col(0)[k] + fctx.theta[1] * ev.col(1)[k];
      if (motion) ym[k] = fctx.theta[2] * ev.col(2)[k];
      if (canal) ym[k] += fctx.theta[3] * ev.col(3)[k];
      yt[k] = yv[k] + ym[k];
    }
    res.vaf_unclipped = ComputeVafs(uw, yv, ym);
    std::vector<double> rr(nw);
    for (size_t k = 0; k < nw; ++k) rr[k] = uw[k] - yt[k];
    res.remnant = EstimateRemnant(rr, data.dt, ev.var_u(), data.runs);
    res.vaf.total = std::max(0.0, res.vaf_unclipped.total);
    res.vaf.visual = std::max(0.0, res.vaf_unclipped.visual);
    res.vaf.motion = std::max(0.0, res.vaf_unclipped.motion);
    res.vaf.visual_partial = std::max(0.0, res.vaf_unclipped.visual_partial);
    res.vaf.motion_partial = std::max(0.0, res.vaf_unclipped.motion_partial);
  }

  // ---- Bounds -----------------------------------------------------------------
  for (int i = 0; i < nf; ++i) {
    const double tol = 1e-6 * (fhi[i] - flo[i]);
    if (xf[i] <= flo[i] + tol || xf[i] >= fhi[i] - tol) res.at_bound.push_back(kParamNames[fi[i]]);
  }
  res.evaluations = ev.evaluations();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

namespace {

std::string JsonNum(double v) {
  if (!std::isfinite(v)) return "null";
  return Num(v);
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Eq. (1) fitted to the runs: the first run's K and omega (the runs agree
// within SameWashout), null without phi.
std::string WashoutJson(const std::vector<WashoutEstimate>& w) {
  if (w.empty()) return "null";
  std::ostringstream os;
  os << "{\"K\": " << JsonNum(w[0].K) << ", \"omega\": " << JsonNum(w[0].omega) << ", \"per_run\": [";
  for (size_t i = 0; i < w.size(); ++i)
    os << (i ? ", " : "") << "{\"K\": " << JsonNum(w[i].K) << ", \"omega\": " << JsonNum(w[i].omega) << "}";
  os << "]}";
  return os.str();
}

std::string RemnantJson(const RemnantEstimate& e) {
  if (!e.valid) return "null";
  std::ostringstream os;
  os << "{\"K_n\": " << JsonNum(e.K_n) << ", \"T_n\": " << JsonNum(e.T_n) << ", \"std_errors\": {\"K_n\": "
     << JsonNum(e.se_K_n) << ", \"T_n\": " << JsonNum(e.se_T_n) << "}, \"K_n_single_run\": "
     << JsonNum(e.K_n_single_run) << ", \"variance\": " << JsonNum(e.variance)
     << ", \"share_of_var_u\": " << JsonNum(e.share_of_var_u) << "}";
  return os.str();
}

std::array<double, kNumParams> ParamArray(const pilot::PilotParams& p) {
  return {p.K_v, p.T_L, p.tau_v, p.K_m, p.tau_m, p.omega_nm, p.zeta_nm};
}

}  // namespace

std::string ToJson(const Result& r) {
  std::ostringstream os;
  const auto pv = ParamArray(r.params);
  auto obj = [&](const std::array<double, kNumParams>& v) {
    os << "{";
    for (int i = 0; i < kNumParams; ++i)
      os << (i ? ", " : "") << JsonString(kParamNames[i]) << ": " << JsonNum(v[i]);
    os << "}";
  };
  os << "{\"model\": " << JsonString(ToString(r.model)) << ",\n";
  os << " \"parameters\": ";
  obj(pv);
  os << ",\n \"std_errors\": ";
  obj(r.std_errors);
  os << ",\n \"vaf\": {\"total\": " << JsonNum(r.vaf.total) << ", \"visual\": " << JsonNum(r.vaf.visual)
     << ", \"motion\": " << JsonNum(r.vaf.motion) << ", \"visual_partial\": " << JsonNum(r.vaf.visual_partial)
     << ", \"motion_partial\": " << JsonNum(r.vaf.motion_partial) << "},\n";
  os << " \"residual_variance\": " << JsonNum(r.residual_variance)
     << ", \"log_likelihood\": " << JsonNum(r.log_likelihood) << ", \"aic\": " << JsonNum(r.aic)
     << ", \"bic\": " << JsonNum(r.bic) << ",\n";
  os << " \"at_bound\": [";
  for (size_t i = 0; i < r.at_bound.size(); ++i) os << (i ? ", " : "") << JsonString(r.at_bound[i]);
  os << "], \"evaluations\": " << r.evaluations << ", \"seconds\": " << JsonNum(r.seconds)
     << ", \"runs\": " << r.runs << ", \"samples\": " << r.samples
     << ",\n \"window\": {\"start\": " << JsonNum(r.window_start) << ", \"seconds\": " << JsonNum(r.window_seconds)
     << ", \"samples\": " << r.samples << "}"
     << ",\n \"washout\": " << WashoutJson(r.washouts)
     << ",\n \"remnant\": " << RemnantJson(r.remnant)
     // How the run-in was handled (issue 5): the model simulated from rest at
     // the first sample, or the semicircular canals' slow initial state
     // estimated alongside (recordings that do not start at t = 0).
     << ",\n \"initial_state\": " << (r.canal_state_estimated ? "\"canal_estimated\"" : "\"rest\"") << "}\n";
  return os.str();
}

std::string FormatTable(const Result& r) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "model %s, %d run(s), %zu window samples (%.2f s from t = %.2f s)\n",
                ToString(r.model).c_str(), r.runs, r.samples, r.window_seconds, r.window_start);
  os << line;
  if (!r.washouts.empty()) os << "washout (Eq. (1) fitted to phi, phi_w): " << DescribeWashout(r.washouts[0]) << "\n";
  os << "parameter      estimate    std.error  (white-CRB)\n";
  const auto pv = ParamArray(r.params);
  const char* units[kNumParams] = {"-", "s", "s", "-", "s", "rad/s", "-"};
  for (int i = 0; i < kNumParams; ++i) {
    if (r.model == ModelKind::kVisual && (i == kKm || i == kTauM)) {
      std::snprintf(line, sizeof line, "%-9s %12s   (not in the visual model)\n", kParamNames[i], "-");
    } else {
      const bool b = std::find(r.at_bound.begin(), r.at_bound.end(), kParamNames[i]) != r.at_bound.end();
      std::snprintf(line, sizeof line, "%-9s %12.5g %12.3g %12.3g  %-5s%s\n", kParamNames[i], pv[i],
                    r.std_errors[i], r.std_errors_white[i], units[i], b ? "  AT BOUND" : "");
    }
    os << line;
  }
  std::snprintf(line, sizeof line,
                "VAF total %.2f %%, visual %.2f %%, motion %.2f %% (channel alone, clipped at 0; unclipped "
                "visual %.1f %%, motion %.1f %%)\n",
                r.vaf.total, r.vaf.visual, r.vaf.motion, r.vaf_unclipped.visual, r.vaf_unclipped.motion);
  os << line;
  std::snprintf(line, sizeof line,
                "VAF partial visual %.2f %%, motion %.2f %% (1 - var(u - u_hat)/var(u - u_hat of the other "
                "channel))\n",
                r.vaf.visual_partial, r.vaf.motion_partial);
  os << line;
  std::snprintf(line, sizeof line,
                "residual variance %.6g rad^2, log-likelihood %.6g, AIC %.6g, BIC %.6g (%d parameters)\n",
                r.residual_variance, r.log_likelihood, r.aic, r.bic, r.num_estimated);
  os << line;
  if (r.remnant.valid) {
    std::snprintf(line, sizeof line,
                  "remnant K_n/(1 + T_n s) w: K_n %.4g +- %.2g rad s^0.5 (%.4g per run), T_n %.4g +- %.2g s, "
                  "%.1f %% of var(u)\n",
                  r.remnant.K_n, r.remnant.se_K_n, r.remnant.K_n_single_run, r.remnant.T_n, r.remnant.se_T_n,
                  r.remnant.share_of_var_u);
    os << line;
  }
  if (r.noise_ar.empty()) {
    os << "noise model: white (output error); std.error: sandwich-corrected for coloured residuals (lag "
       << r.hac_lag << ")\n";
  } else {
    os << "noise model: AR(" << r.noise_ar.size() << "), a =";
    for (double a : r.noise_ar) os << " " << a;
    os << " (prewhitened ML); std.error: sandwich CRB on whitened residuals (lag " << r.hac_lag << ")\n";
  }
  std::snprintf(line, sizeof line, "%ld model evaluations, %.3f s, seed %llu%s\n", r.evaluations,
                r.seconds, static_cast<unsigned long long>(r.seed),
                r.canal_state_estimated ? ", canal initial state estimated" : "");
  os << line;
  return os.str();
}

}  // namespace cybercue::ident
