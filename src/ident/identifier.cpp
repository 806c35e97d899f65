#include "cybercue/ident/identifier.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "cybercue/error.h"
#include "cybercue/ident/channel.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/param_layout.h"
#include "cybercue/ident/stages.h"
#include "cybercue/ident/structure.h"
#include "cybercue/io/number.h"
#include "identifier_internal.h"

namespace cybercue::ident {
namespace {

constexpr double kCanalTimeConstant = 5.9;  // s, slow pole of Hsc (seed Fig. 4)
// First steps of the polishes, as fractions of a parameter's range: the
// nonlinear parameters' polish after the global search, and the first refit
// after the noise model is estimated (later refits use 0.001).
constexpr double kNonlinearPolishStep = 0.02;
constexpr double kNoisePolishFirstStep = 0.01;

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
  // The cost covers samples [window_begin, end) of the record.
  Evaluator(const Data& d, bool motion, bool canal, size_t window_begin)
      : d_(d), motion_(motion), canal_(canal && motion) {
    n_ = d.e.size();
    wb_ = window_begin;
    nw_ = n_ - wb_;
    if (motion_) {
      wsc_ = FilterCubicHold(pilot::SemicircularCanalTf(), d.dt, d.phi_w);
      if (canal_) {
        g_.resize(n_);
        for (size_t k = 0; k < n_; ++k) g_[k] = std::exp(-static_cast<double>(k) * d.dt / kCanalTimeConstant);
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
  // A(q) needs q samples before the window; a window that starts within q
  // samples of the record's start takes the signals as zero before it, the
  // rest assumption of the model (they were read from outside the record).
  void SetWhitening(const std::vector<double>& a) {
    ar_ = a;
    const size_t q = ar_.size();
    uw_.resize(nw_);
    for (size_t k = 0; k < nw_; ++k) {
      double v = d_.u[wb_ + k];
      for (size_t i = 1; i <= q; ++i)
        if (wb_ + k >= i) v -= ar_[i - 1] * d_.u[wb_ + k - i];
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
    const size_t lead = std::min(q, wb_);  // samples before the window in the record
    std::fill(tmp_.begin(), tmp_.begin() + static_cast<long>(q - lead), 0.0);
    DelaySamples(z.data(), n_, tau, d_.dt, wb_ - lead, n_, tmp_.data() + (q - lead));
    for (size_t k = 0; k < nw_; ++k) {
      double v = tmp_[k + q];
      for (size_t i = 1; i <= q; ++i) v -= ar_[i - 1] * tmp_[k + q - i];
      out[k] = v;
    }
  }

  // The same columns over the whole run (for SimulateModel).
  void ComputeFull(double tau_v, double tau_m, double w, double z, std::vector<double>* r1, std::vector<double>* r2,
                   std::vector<double>* r3) {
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
        s00 += a * a;
        s01 += a * b;
        s02 += a * c;
        s11 += b * b;
        s12 += b * c;
        s22 += c * c;
        g0 += a * y;
        g1 += b * y;
        g2 += c * y;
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

// The costs the stages minimise, over one Evaluator and a parameter layout.
//   nonlinear space: the variable-projection RSS (gains by least squares) at
//                    (tau_v, (tau_m), omega_nm, zeta_nm), gains into vp_theta;
//   full space:      the RSS at all free parameters (the canal nuisance
//                    coefficient, if any, projected out), gains into theta.
// Both scaled by `scale` (1/u'u of the current, possibly prewhitened, u).
struct Fit {
  Fit(Evaluator& e, const ParamLayout& l) : ev(e), lay(l), scale(1.0 / std::max(e.uu(), 1e-300)) {}

  double VpCost(const std::vector<double>& x) {
    ev.Compute(lay.GetNonlinear(x, kTauV), lay.GetNonlinear(x, kTauM), lay.GetNonlinear(x, kOmegaNm),
               lay.GetNonlinear(x, kZetaNm));
    return ev.Project(vp_theta) * scale;
  }
  // Fills the columns and the linear coefficients theta = (K_v, K_v T_L, K_m)
  // of the full vector x.
  void ComputeFull(const std::vector<double>& x) {
    ev.Compute(lay.Get(x, kTauV), lay.Get(x, kTauM), lay.Get(x, kOmegaNm), lay.Get(x, kZetaNm));
    theta[0] = lay.Get(x, kKv);
    theta[1] = lay.Get(x, kKv) * lay.Get(x, kTL);
    if (lay.motion()) theta[2] = lay.Get(x, kKm);
  }
  double FullCost(const std::vector<double>& x) {
    ComputeFull(x);
    return ev.RssFixed(theta) * scale;
  }
  Objective VpObjective() {
    return [this](const std::vector<double>& x) { return VpCost(x); };
  }
  Objective FullObjective() {
    return [this](const std::vector<double>& x) { return FullCost(x); };
  }

  Evaluator& ev;
  const ParamLayout& lay;
  double scale;
  double vp_theta[4] = {0, 0, 0, 0};
  double theta[4] = {0, 0, 0, 0};
};

}  // namespace

std::string ToString(ModelKind k) {
  switch (k) {
    case ModelKind::kAuto:
      return "auto";
    case ModelKind::kMultimodal:
      return "multimodal";
    case ModelKind::kVisual:
      return "visual";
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

Vaf ComputeVafs(const std::vector<double>& u, const std::vector<double>& visual, const std::vector<double>& motion) {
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

std::string ToString(InitialState s) {
  switch (s) {
    case InitialState::kAuto:
      return "auto";
    case InitialState::kRest:
      return "rest";
    case InitialState::kEstimate:
      return "estimate";
  }
  return "?";
}

InitialState ParseInitialState(const std::string& s) {
  if (s == "auto") return InitialState::kAuto;
  if (s == "rest") return InitialState::kRest;
  if (s == "estimate") return InitialState::kEstimate;
  throw InputError("--initial-state: unknown value '" + s + "' (expected auto, rest or estimate)");
}

RecordStart CheckRecordStart(const Data& d) {
  RecordStart st;
  if (std::abs(d.t0) >= 0.5 * d.dt) {
    st.at_rest = false;
    st.reason = "the record starts at t = " + io::FormatNumber(d.t0) + " s, not at 0";
    return st;
  }
  // |x[0]| / rms(x) and |x[1] - x[0]| / rms(x[k+1] - x[k]) over the whole
  // record (0 for a signal that is zero throughout).
  auto level = [](const std::vector<double>& x) {
    double ss = 0.0;
    for (double v : x) ss += v * v;
    const double rms = std::sqrt(ss / static_cast<double>(x.size()));
    return rms > 0.0 ? std::abs(x[0]) / rms : 0.0;
  };
  auto slope = [](const std::vector<double>& x) {
    double ss = 0.0;
    for (size_t k = 1; k < x.size(); ++k) ss += (x[k] - x[k - 1]) * (x[k] - x[k - 1]);
    const double rms = std::sqrt(ss / static_cast<double>(x.size() - 1));
    return rms > 0.0 ? std::abs(x[1] - x[0]) / rms : 0.0;
  };
  std::vector<double> phi;
  if (!d.phi.empty()) {
    st.signal = "phi";
    phi = d.phi;
  } else if (!d.ft.empty()) {
    st.signal = "ft - e";
    phi.resize(d.e.size());
    for (size_t k = 0; k < phi.size(); ++k) phi[k] = d.ft[k] - d.e[k];
  } else {
    st.signal = "u";
    phi = d.u;
  }
  if (phi.size() < 2) return st;  // PrepareData refuses such records
  st.ratio = level(phi);
  st.slope_ratio = slope(phi);
  if (d.motion_present()) {
    st.signal += " and phi_w";
    st.ratio = std::max(st.ratio, level(d.phi_w));
    st.slope_ratio = std::max(st.slope_ratio, slope(d.phi_w));
  }
  st.at_rest = st.ratio <= kRestRatio && st.slope_ratio <= kRestSlopeRatio;
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "%s at the first sample: level %.3g and first difference %.3g of their RMS over the record "
                "(%s %g and %g)",
                st.signal.c_str(), st.ratio, st.slope_ratio, st.at_rest ? "at rest: <=" : "not at rest: above",
                kRestRatio, kRestSlopeRatio);
  st.reason = buf;
  return st;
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

void CheckRunsMatch(const std::vector<RunSignals>& runs) {
  if (runs.empty()) throw InputError("identify: no runs given");
  const RunSignals& r0 = runs[0];
  const size_t n = r0.t.size();
  for (const auto& r : runs) {
    const size_t m = r.t.size();
    if (r.e.size() != m || r.phi_w.size() != m || r.u.size() != m || (!r.ft.empty() && r.ft.size() != m) ||
        (!r.fd.empty() && r.fd.size() != m) || (!r.phi.empty() && r.phi.size() != m))
      throw InputError(r.name + ": columns t, e, phi_w, u have different lengths");
  }
  for (size_t i = 1; i < runs.size(); ++i) {
    const auto& r = runs[i];
    if (r.t.size() != n)
      throw InputError("runs " + r0.name + " (" + std::to_string(n) + " samples) and " + r.name + " (" +
                       std::to_string(r.t.size()) +
                       " samples) have different lengths; average runs of one condition only");
    for (size_t k = 0; k < n; ++k)
      if (std::abs(r.t[k] - r0.t[k]) > kSampleTimeTolRel * std::max(1.0, std::abs(r0.t[k])))
        throw InputError("runs " + r0.name + " and " + r.name + " have different sample times (row " +
                         std::to_string(k + 1) + ": t = " + io::FormatNumber(r0.t[k]) + " vs " +
                         io::FormatNumber(r.t[k]) + ")");
    auto same = [&](const std::vector<double>& a, const std::vector<double>& b, const char* col) {
      if (a.empty() || b.empty()) return;
      for (size_t k = 0; k < n; ++k)
        if (std::abs(a[k] - b[k]) > kForcingTol)
          throw InputError("runs " + r0.name + " and " + r.name + " have different forcing functions (" + col +
                           " differs at t = " + io::FormatNumber(r0.t[k]) + " s); average runs of one condition only");
    };
    same(r0.ft, r.ft, "ft");
    same(r0.fd, r.fd, "fd");
  }
}

RunSignals AverageRunSignals(const std::vector<RunSignals>& runs) {
  CheckRunsMatch(runs);
  const RunSignals& r0 = runs[0];
  const size_t n = r0.t.size();
  RunSignals a;
  a.name = r0.name;
  a.t = r0.t;
  a.ft = r0.ft;
  a.fd = r0.fd;
  bool all_phi = true;
  for (const auto& r : runs) all_phi = all_phi && !r.phi.empty();
  a.e.assign(n, 0.0);
  a.phi_w.assign(n, 0.0);
  a.u.assign(n, 0.0);
  if (all_phi) a.phi.assign(n, 0.0);
  // Summed in run order, then scaled by 1/runs (one run: bit for bit itself).
  for (const auto& r : runs)
    for (size_t k = 0; k < n; ++k) {
      if (all_phi) a.phi[k] += r.phi[k];
      a.e[k] += r.e[k];
      a.phi_w[k] += r.phi_w[k];
      a.u[k] += r.u[k];
    }
  const double inv = 1.0 / static_cast<double>(runs.size());
  for (size_t k = 0; k < n; ++k) {
    if (all_phi) a.phi[k] *= inv;
    a.e[k] *= inv;
    a.phi_w[k] *= inv;
    a.u[k] *= inv;
  }
  return a;
}

void ApplyTaskForcing(Options* o, const task::TaskParams& task) {
  o->target_omega = task.target.omega;
  o->disturbance_omega = task.disturbance.omega;
  std::vector<double> omegas = task.target.omega;
  omegas.insert(omegas.end(), task.disturbance.omega.begin(), task.disturbance.omega.end());
  o->min_window_seconds = ForcingCommonPeriod(omegas);
}

Data PrepareData(const std::vector<RunSignals>& runs, const Options& o) {
  if (runs.empty()) throw InputError("identify: no runs given");
  Data d;
  d.runs = static_cast<int>(runs.size());
  const RunSignals& r0 = runs[0];
  for (const auto& r : runs) {
    d.files.push_back(r.name);
    const size_t n = r.t.size();
    if (r.e.size() != n || r.phi_w.size() != n || r.u.size() != n || (!r.ft.empty() && r.ft.size() != n) ||
        (!r.fd.empty() && r.fd.size() != n) || (!r.phi.empty() && r.phi.size() != n))
      throw InputError(r.name + ": columns t, e, phi_w, u have different lengths");
    if (n < 4)
      throw InputError(r.name + ": too few samples: " + std::to_string(n) + " rows; the window needs at least " +
                       std::to_string(o.min_window_samples));
    auto check_finite = [&](const std::vector<double>& v, const char* col) {
      for (size_t k = 0; k < v.size(); ++k)
        if (!std::isfinite(v[k]))
          throw InputError(r.name + ": row " + std::to_string(k + 1) +
                           " (t = " + (std::isfinite(r.t[k]) ? io::FormatNumber(r.t[k]) : std::string("?")) +
                           " s): " + col + " is not finite (" + io::FormatNumber(v[k]) + ")");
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
                         ": t = " + io::FormatNumber(r.t[k]) + " s, expected " + io::FormatNumber(expect) + " s");
    }
  }
  CheckRunsMatch(runs);
  const size_t n = r0.t.size();
  d.dt = r0.t[1] - r0.t[0];
  // Runs of different washouts must not be averaged: Eq. (1)
  // fitted to each run's phi and phi_w.
  bool all_phi = true;
  for (const auto& r : runs) all_phi = all_phi && !r.phi.empty();
  if (all_phi) {
    for (const auto& r : runs) d.washouts.push_back(EstimateWashout(r.phi, r.phi_w, d.dt));
    if (o.check_same_washout) CheckSameWashout(d.files, d.washouts);
  }
  d.t0 = r0.t[0];
  {
    RunSignals avg = AverageRunSignals(runs);
    d.ft = std::move(avg.ft);
    d.fd = std::move(avg.fd);
    d.e = std::move(avg.e);
    d.phi_w = std::move(avg.phi_w);
    d.u = std::move(avg.u);
    d.phi = std::move(avg.phi);
  }
  if (!std::isfinite(o.window_start))
    throw InputError("--window-start: must be a finite time in s, got " + io::FormatNumber(o.window_start));
  if (!(o.window_start >= d.t0 - 1e-9))
    throw InputError(r0.name + ": window start " + io::FormatNumber(o.window_start) +
                     " s is before the first sample (t = " + io::FormatNumber(d.t0) + " s)");
  const double idx = std::ceil((o.window_start - d.t0) / d.dt - 1e-6);
  d.window_begin = static_cast<size_t>(std::max(0.0, idx));
  const size_t nw = d.window_begin < n ? n - d.window_begin : 0;
  // Runs that are too short: every run has the config's length,
  // unless the window start is given explicitly and the window still spans
  // the forcing functions' common period (every forcing sine whole).
  if (o.run_ticks > 0 && static_cast<long>(n) < o.run_ticks) {
    const double wlen = static_cast<double>(nw) * d.dt;
    const bool exempt = o.window_start_explicit && wlen >= o.min_window_seconds - 0.5 * d.dt;
    if (!exempt) {
      if (o.window_start_explicit)
        throw InputError(r0.name + ": " + std::to_string(n) + " samples, fewer than the " +
                         std::to_string(o.run_ticks) + " of the experiment config's run, and the window from t = " +
                         io::FormatNumber(o.window_start) + " s is " + io::FormatNumber(wlen) +
                         " s, shorter than the forcing's period of " + io::FormatNumber(o.min_window_seconds) + " s");
      throw InputError(r0.name + ": " + std::to_string(n) + " samples, fewer than the " + std::to_string(o.run_ticks) +
                       " of the experiment config's run (a truncated run?); give --window-start explicitly "
                       "to accept a shorter run whose window spans at least " +
                       io::FormatNumber(o.min_window_seconds) + " s");
    }
  }
  if (nw < static_cast<size_t>(o.min_window_samples))
    throw InputError(r0.name + ": too few samples: " + std::to_string(n) + " rows (t = " + io::FormatNumber(d.t0) +
                     " .. " + io::FormatNumber(r0.t.back()) + " s) leave " + std::to_string(nw) +
                     " in the window from t = " + io::FormatNumber(o.window_start) + " s; need at least " +
                     std::to_string(o.min_window_samples));
  return d;
}

ModelOutput SimulateModel(const Data& data, const pilot::PilotParams& p) {
  const bool motion = data.motion_present() && p.K_m != 0.0;
  Evaluator ev(data, motion, false, data.window_begin);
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

namespace {

// The model Identify() fits, whether the canal initial state is a nuisance
// parameter, and the first sample of the cost window; refuses what cannot be
// identified.
struct ModelChoice {
  ModelKind kind = ModelKind::kMultimodal;
  bool motion = true;
  bool canal = false;
  size_t cost_begin = 0;  // first sample of the cost window
  RecordStart start;
};

ModelChoice ChooseModel(const Data& data, const Options& o) {
  const bool has_motion = data.motion_present();
  ModelChoice c;
  c.kind = o.model;
  if (c.kind == ModelKind::kAuto) c.kind = has_motion ? ModelKind::kMultimodal : ModelKind::kVisual;
  const std::string label = data.files.empty() ? std::string("identify") : data.files[0];
  if (c.kind == ModelKind::kMultimodal && !has_motion)
    throw InputError(label +
                     ": phi_w is zero throughout, so the motion channel (K_m, tau_m) "
                     "cannot be identified; use --model visual");
  c.motion = c.kind == ModelKind::kMultimodal;
  for (int i = 0; i < kNumParams; ++i)
    if (!(o.bounds.lo[i] < o.bounds.hi[i]))
      throw InputError(std::string("identify: empty bounds for ") + kParamNames[i]);

  // The record's start: judged, then handled as asked (auto: by the judgement).
  RecordStart& st = c.start;
  st = CheckRecordStart(data);
  const std::string found = st.reason;
  InitialState is = o.initial_state;
  if (is == InitialState::kAuto) is = st.at_rest ? InitialState::kRest : InitialState::kEstimate;
  st.initial_state = is;
  c.canal = c.motion && is == InitialState::kEstimate;
  c.cost_begin = data.window_begin;
  const std::string asked = o.initial_state == InitialState::kAuto ? "" : " (--initial-state " + ToString(is) + ")";
  if (is == InitialState::kRest) {
    st.handling = "rest";
    st.reason = found + "; the model starts from rest at the first sample" + asked;
  } else {
    const size_t settle = static_cast<size_t>(std::ceil(kSettlingSeconds / data.dt - 1e-9));
    const std::string canal = c.canal ? "the canals' slow initial state is estimated, " : "";
    if (data.window_begin >= settle) {
      st.handling = "settled_before_window";
      st.reason = found + "; " + canal + "the fast modes settle in the " +
                  io::FormatNumber(static_cast<double>(data.window_begin) * data.dt) + " s before the window" + asked;
    } else {
      c.cost_begin = settle;
      st.handling = "transient_discarded";
      st.discarded_seconds = static_cast<double>(settle - data.window_begin) * data.dt;
      st.reason = found + "; " + canal + "the first " + io::FormatNumber(st.discarded_seconds) +
                  " s of the window are discarded so that the fast modes settle (" +
                  io::FormatNumber(kSettlingSeconds) + " s from the first sample)" + asked;
    }
  }
  const size_t n = data.e.size();
  const size_t nw = c.cost_begin < n ? n - c.cost_begin : 0;
  if (c.cost_begin > data.window_begin && nw < static_cast<size_t>(o.min_window_samples))
    throw InputError(label + ": the record does not start at rest and discarding the first " +
                     io::FormatNumber(kSettlingSeconds) + " s leaves " + std::to_string(nw) +
                     " samples in the window; need at least " + std::to_string(o.min_window_samples));
  return c;
}

}  // namespace

namespace internal {
RecordHandling HandleRecordStart(const Data& data, const Options& o, bool motion) {
  Options m = o;
  m.model = motion ? ModelKind::kMultimodal : ModelKind::kVisual;
  const ModelChoice c = ChooseModel(data, m);
  RecordHandling h;
  h.start = c.start;
  h.cost_begin = c.cost_begin;
  h.estimate = c.start.initial_state == InitialState::kEstimate;
  return h;
}
}  // namespace internal

namespace {

// Stages 1 and 2 in the nonlinear space: the global search (unless
// global_search is off: then from `initial`), then a polish. Leaves the
// columns and vp_theta at the optimum.
std::vector<double> SearchNonlinear(Fit& fit, const Options& o) {
  const ParamLayout& lay = fit.lay;
  const SearchBox box{lay.NonlinearLower(o.bounds), lay.NonlinearUpper(o.bounds)};
  const int n = lay.nonlinear_size();
  const std::vector<double> init = lay.PackNonlinear(o.initial.value_or(pilot::PilotParams{}));
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::clamp(init[i], box.lo[i], box.hi[i]);
  const Objective f = fit.VpObjective();
  if (o.global_search) x = GlobalSearch(f, box, {o.global_method, o.max_global_evaluations, o.seed});
  std::vector<double> step(n);
  for (int i = 0; i < n; ++i) step[i] = kNonlinearPolishStep * (box.hi[i] - box.lo[i]);
  x = Polish(f, box, x, step, 2000);
  fit.VpCost(x);  // refreshes the columns and the gains at the optimum
  return x;
}

// Stage 2 over every free parameter, from the nonlinear optimum and its
// least-squares gains (K_v, T_L = (K_v T_L)/K_v, K_m).
std::vector<double> PolishAll(Fit& fit, const Options& o, const std::vector<double>& xn,
                              std::vector<double>* first_step) {
  const ParamLayout& lay = fit.lay;
  const SearchBox box{lay.Lower(o.bounds), lay.Upper(o.bounds)};
  const int nf = lay.size();
  const double a = fit.vp_theta[0], b = fit.vp_theta[1];
  const double kv = a;
  const double tl = std::abs(a) > 1e-300 ? b / a : 0.0;
  std::vector<double> xf(nf);
  for (int i = 0; i < nf; ++i) {
    const int p = lay.free()[static_cast<size_t>(i)];
    const double v = p == kKv ? kv : p == kTL ? tl : p == kKm ? fit.vp_theta[2] : lay.GetNonlinear(xn, p);
    xf[i] = std::clamp(v, box.lo[i], box.hi[i]);
  }
  std::vector<double> step(nf);
  for (int i = 0; i < nf; ++i)
    step[i] = std::max(1e-4 * (box.hi[i] - box.lo[i]),
                       std::min(1e-3 * std::max(std::abs(xf[i]), 1e-3), 0.1 * (box.hi[i] - box.lo[i])));
  *first_step = step;
  return Polish(fit.FullObjective(), box, xf, step, 3000);
}

// Stage 3, coloured-noise ML (noise_ar_order > 0): AR(p) from the current
// fit's residual, prewhitening, local refit, iterated until the coefficients
// settle (a fixed point, so the result does not depend on which white-noise
// optimum the search started from). Returns the AR coefficients (empty:
// white) and leaves the evaluator prewhitened by them.
std::vector<double> FitNoiseModel(Fit& fit, const Options& o, std::vector<double>* xf) {
  const SearchBox box{fit.lay.Lower(o.bounds), fit.lay.Upper(o.bounds)};
  ArRefit refit;
  refit.residual = [&] {
    fit.ComputeFull(*xf);
    fit.ev.RssFixed(fit.theta);
    std::vector<double> rr;
    fit.ev.Residual(fit.theta, &rr);
    return rr;
  };
  refit.whiten = [&](const std::vector<double>& ar) {
    fit.ev.SetWhitening(ar);
    if (!ar.empty()) fit.scale = 1.0 / std::max(fit.ev.uu(), 1e-300);
  };
  refit.refit = [&](int round) {
    std::vector<double> step(box.lo.size());
    for (size_t i = 0; i < step.size(); ++i)
      step[i] = (round == 0 ? kNoisePolishFirstStep : 0.001) * (box.hi[i] - box.lo[i]);
    *xf = Polish(fit.FullObjective(), box, *xf, step, 3000);
  };
  return FitArNoise(o.noise_ar_order, refit);
}

// Stage 4: the Jacobian at the optimum (analytic in the gains, central
// differences in the nonlinear parameters, on the prewhitened signals when
// there is a noise model) and the covariance from it.
void Uncertainty(Fit& fit, bool canal, const std::vector<double>& xf, const std::vector<double>& resid, Result* res) {
  const ParamLayout& lay = fit.lay;
  Evaluator& ev = fit.ev;
  const size_t nw = ev.nw();
  const int nf = lay.size();
  const int np = nf + (canal ? 1 : 0);
  Eigen::MatrixXd J(static_cast<long>(nw), np);
  // Linear-parameter sensitivities at the optimum.
  const double kv = lay.Get(xf, kKv), tl = lay.Get(xf, kTL);
  const int ikv = lay.Position(kKv), itl = lay.Position(kTL), ikm = lay.Position(kKm);
  for (size_t k = 0; k < nw; ++k) {
    J(static_cast<long>(k), ikv) = ev.col(0)[k] + tl * ev.col(1)[k];
    J(static_cast<long>(k), itl) = kv * ev.col(1)[k];
    if (lay.motion()) J(static_cast<long>(k), ikm) = ev.col(2)[k];
    if (canal) J(static_cast<long>(k), np - 1) = ev.col(3)[k];
  }
  const double alpha = canal ? fit.theta[3] : 0.0;
  auto model_out = [&](const std::vector<double>& xx, std::vector<double>* y) {
    fit.ComputeFull(xx);
    if (canal) fit.theta[3] = alpha;
    y->assign(nw, 0.0);
    for (int i = 0; i < ev.p(); ++i)
      for (size_t k = 0; k < nw; ++k) (*y)[k] += fit.theta[i] * ev.col(i)[k];
  };
  std::vector<double> yp, ym;
  for (int p : lay.nonlinear()) {
    const int i = lay.Position(p);
    // Delays in absolute steps (s), the neuromuscular parameters relative.
    const double h = (p == kTauV || p == kTauM) ? 1e-5 : 1e-5 * std::max(std::abs(xf[i]), 0.1);
    std::vector<double> xp = xf, xm = xf;
    xp[i] += h;
    xm[i] -= h;
    model_out(xp, &yp);
    model_out(xm, &ym);
    for (size_t k = 0; k < nw; ++k) J(static_cast<long>(k), i) = (yp[k] - ym[k]) / (2.0 * h);
  }
  const Covariance cov = EstimateCovariance(J, resid, res->residual_variance);
  res->hac_lag = cov.hac_lag;
  res->std_errors.fill(std::numeric_limits<double>::quiet_NaN());
  res->std_errors_white.fill(std::numeric_limits<double>::quiet_NaN());
  if (cov.valid)
    for (int i = 0; i < nf; ++i) {
      const auto p = static_cast<size_t>(lay.free()[static_cast<size_t>(i)]);
      res->std_errors_white[p] = std::sqrt(std::max(0.0, cov.white(i, i)));
      res->std_errors[p] = std::sqrt(std::max(0.0, cov.sandwich(i, i)));
    }
}

// Stage 5: the VAFs over the window on the unwhitened signals, and the
// remnant model fitted to the residual, at the estimate xf. (The columns are
// recomputed there: the covariance stage left them at a perturbed point.)
void VafsAndRemnant(Fit& fit, bool canal, bool prewhitened, const std::vector<double>& xf, const Data& data,
                    Result* res) {
  Evaluator& ev = fit.ev;
  if (prewhitened) ev.SetWhitening({});
  fit.ComputeFull(xf);
  ev.RssFixed(fit.theta);
  const size_t nw = ev.nw();
  std::vector<double> yv(nw), ym(nw, 0.0), yt(nw);
  const auto& uw = ev.uw();
  for (size_t k = 0; k < nw; ++k) {
    yv[k] = fit.theta[0] * ev.col(0)[k] + fit.theta[1] * ev.col(1)[k];
    if (fit.lay.motion()) ym[k] = fit.theta[2] * ev.col(2)[k];
    if (canal) ym[k] += fit.theta[3] * ev.col(3)[k];
    yt[k] = yv[k] + ym[k];
  }
  res->vaf_unclipped = ComputeVafs(uw, yv, ym);
  std::vector<double> rr(nw);
  for (size_t k = 0; k < nw; ++k) rr[k] = uw[k] - yt[k];
  res->remnant = EstimateRemnant(rr, data.dt, ev.var_u(), data.runs);
  res->vaf = ClipAtZero(res->vaf_unclipped);
}

// The quality flags' inputs at the estimate xf: the near-bound band of a
// parameter is the largest first step of the polishes it went through (the
// nonlinear polish, the full polish with steps full_step, the first noise-
// model refit): BOBYQA moves a start that lies within its initial step of a
// bound out to bound + step, so an estimate left there was never improved.
QualityInputs QualityInputsFor(const ParamLayout& lay, const Options& o, const std::vector<double>& xf,
                               const std::vector<double>& full_step, const Result& res) {
  QualityInputs q;
  q.layout = lay;
  q.lo = o.bounds.lo;
  q.hi = o.bounds.hi;
  q.std_error = res.std_errors;
  q.vaf_total_unclipped = res.vaf_unclipped.total;
  q.min_vaf = o.min_vaf;
  for (int i = 0; i < lay.size(); ++i) {
    const auto p = static_cast<size_t>(lay.free()[static_cast<size_t>(i)]);
    const double range = o.bounds.hi[p] - o.bounds.lo[p];
    double band = full_step[static_cast<size_t>(i)];
    if (lay.NonlinearPosition(static_cast<int>(p)) >= 0) band = std::max(band, kNonlinearPolishStep * range);
    if (o.noise_ar_order > 0) band = std::max(band, kNoisePolishFirstStep * range);
    q.first_step[p] = band;
    q.value[p] = xf[static_cast<size_t>(i)];
  }
  return q;
}

// The result of the fit xf under the noise model ar (empty: white): the
// likelihood of the (prewhitened) residual, the standard errors, the VAFs
// and the remnant on the unwhitened signals, the bounds and the quality flags.
void EvaluateFit(Fit& fit, const ModelChoice& model, const Options& o, const Data& data, const std::vector<double>& xf,
                 const std::vector<double>& ar, const std::vector<double>& full_step, Result* out) {
  Evaluator& ev = fit.ev;
  const ParamLayout& lay = fit.lay;
  const bool canal = model.canal;
  Result& res = *out;
  ev.SetWhitening(ar);
  res.noise_ar = ar;
  res.params = lay.Unpack(xf);
  fit.ComputeFull(xf);
  ev.RssFixed(fit.theta);  // the canal coefficient, if any
  std::vector<double> resid;
  const double rss = ev.Residual(fit.theta, &resid);
  const double N = static_cast<double>(ev.nw());
  const int nf = lay.size();
  res.residual_variance = rss / N;
  res.log_likelihood = -0.5 * N * (std::log(2.0 * std::numbers::pi * res.residual_variance) + 1.0);
  res.num_estimated = nf + 1 + (canal ? 1 : 0) + static_cast<int>(ar.size());
  res.aic = 2.0 * res.num_estimated - 2.0 * res.log_likelihood;
  res.bic = res.num_estimated * std::log(N) - 2.0 * res.log_likelihood;

  Uncertainty(fit, canal, xf, resid, &res);
  VafsAndRemnant(fit, canal, !ar.empty(), xf, data, &res);

  // Estimates on a bound (within 1e-6 of its range).
  res.at_bound.clear();
  const std::vector<double> flo = lay.Lower(o.bounds), fhi = lay.Upper(o.bounds);
  for (int i = 0; i < nf; ++i) {
    const double tol = kAtBoundTolRel * (fhi[i] - flo[i]);
    if (xf[i] <= flo[i] + tol || xf[i] >= fhi[i] - tol)
      res.at_bound.push_back(kParamNames[static_cast<size_t>(lay.free()[static_cast<size_t>(i)])]);
  }
  res.quality = AssessQuality(QualityInputsFor(lay, o, xf, full_step, res));
}

}  // namespace

double LargestArRoot(const std::vector<double>& a) {
  const int p = static_cast<int>(a.size());
  if (p == 0) return 0.0;
  if (p == 1) return std::abs(a[0]);
  // Companion matrix of z^p - a_1 z^(p-1) - ... - a_p.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p, p);
  for (int i = 0; i < p; ++i) C(0, i) = a[static_cast<size_t>(i)];
  for (int i = 1; i < p; ++i) C(i, i - 1) = 1.0;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(C, false).eigenvalues();
  double m = 0.0;
  for (int i = 0; i < p; ++i) m = std::max(m, std::abs(ev(i)));
  return m;
}

Result Identify(const Data& data, const Options& o) {
  if (o.structure) return internal::IdentifyWithStructure(data, o);
  // A motion channel cannot be identified from a record without motion: it is
  // dropped with a note, as a model file's is, so one --model serves a plan's
  // motion and no-motion runs alike.
  if (o.model == ModelKind::kMultimodal && !data.motion_present()) {
    Options visual = o;
    visual.model = ModelKind::kVisual;
    Result r = Identify(data, visual);
    r.notes.insert(r.notes.begin(), "motion channel (K_m, tau_m) dropped: phi_w is zero throughout");
    return r;
  }
  const auto t_start = std::chrono::steady_clock::now();
  const ModelChoice model = ChooseModel(data, o);
  const bool canal = model.canal;
  Evaluator ev(data, model.motion, canal, model.cost_begin);
  const ParamLayout lay(model.motion);
  Fit fit(ev, lay);

  const std::vector<double> xn = SearchNonlinear(fit, o);
  std::vector<double> full_step;
  std::vector<double> xf = PolishAll(fit, o, xn, &full_step);
  const std::vector<double> xf_white = xf;  // the plain output-error fit
  const std::vector<double> ar = FitNoiseModel(fit, o, &xf);

  // The fit at the optimum, and its likelihood.
  Result res;
  res.model = model.kind;
  res.seed = o.seed;
  res.canal_state_estimated = canal;
  res.runs = data.runs;
  res.samples = ev.nw();
  res.record_start = model.start;
  res.window_start = data.t0 + static_cast<double>(model.cost_begin) * data.dt;
  res.window_seconds = static_cast<double>(ev.nw()) * data.dt;
  res.washouts = data.washouts;

  NoiseModelFits fits;
  fits.evaluate = [&](bool white, Result* r) {
    EvaluateFit(fit, model, o, data, white ? xf_white : xf, white ? std::vector<double>{} : ar, full_step, r);
  };
  fits.df_error = [&](const std::vector<FrfPoint>& pts, const Result& r, bool) {
    const pilot::PilotParams& p = r.params;
    Response hpm;
    if (model.motion) hpm = [&](double w) { return pilot::Hpm(p, w); };
    return DescribingFunctionError(
        pts, [&](double w) { return pilot::Hpv(p, w); }, hpm);
  };
  ChooseNoiseModel(ar, data, o, fits, &res);
  res.evaluations = ev.evaluations();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace cybercue::ident
