// The general evaluator of pilot-model structures (structure.h), the
// built-ins and --model's resolution.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include <Eigen/Dense>

#include "cybercue/config/model_file.h"
#include "cybercue/error.h"
#include "cybercue/ident/channel.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/stages.h"
#include "cybercue/ident/structure.h"
#include "identifier_internal.h"

namespace cybercue::ident {

using pilot::ChannelInput;
using pilot::ChannelSpec;
using pilot::Equalisation;
using pilot::ModelParam;
using pilot::ModelStructure;
using pilot::ParamRole;
using pilot::Vestibular;

// ------------------------------------------------------------ built-ins

pilot::ModelStructure BuiltInStructure(const std::string& name, const Bounds& b) {
  if (name != "multimodal" && name != "visual")
    throw InputError("--model: unknown built-in '" + name + "' (expected multimodal, visual or a model file)");
  const pilot::PilotParams st;
  const auto s = ToArray(st);
  ModelStructure m;
  m.name = name;
  m.source = "built-in";
  auto add = [&](int i, ParamRole role, int ch) {
    ModelParam p;
    p.name = kParamNames[static_cast<size_t>(i)];
    p.role = role;
    p.channel = ch;
    p.lo = b.lo[static_cast<size_t>(i)];
    p.hi = b.hi[static_cast<size_t>(i)];
    p.start = std::clamp(s[static_cast<size_t>(i)], p.lo, p.hi);
    m.params.push_back(p);
    return static_cast<int>(m.params.size()) - 1;
  };
  ChannelSpec v;
  v.name = "visual";
  v.input = ChannelInput::kError;
  v.equalisation = Equalisation::kLead;
  v.vestibular = Vestibular::kNone;
  v.gain = add(kKv, ParamRole::kGain, 0);
  v.lead = add(kTL, ParamRole::kLead, 0);
  v.delay = add(kTauV, ParamRole::kDelay, 0);
  m.channels.push_back(v);
  if (name == "multimodal") {
    ChannelSpec mo;
    mo.name = "motion";
    mo.input = ChannelInput::kAcceleration;
    mo.equalisation = Equalisation::kGain;
    mo.vestibular = Vestibular::kCanals;
    mo.gain = add(kKm, ParamRole::kGain, 1);
    mo.delay = add(kTauM, ParamRole::kDelay, 1);
    m.channels.push_back(mo);
  }
  m.omega_nm = add(kOmegaNm, ParamRole::kOmegaNm, -1);
  m.zeta_nm = add(kZetaNm, ParamRole::kZetaNm, -1);
  return m;
}

pilot::ModelStructure ResolveModel(const std::string& arg) {
  if (arg == "multimodal" || arg == "visual") return BuiltInStructure(arg);
  if (arg.empty()) throw InputError("--model: empty (expected multimodal, visual or a model file)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(arg, ec))
    throw InputError("--model: '" + arg + "' is neither a built-in model (multimodal, visual) nor a model file");
  return config::LoadModelFile(arg);
}

bool IsSeedStructure(const ModelStructure& m) {
  auto named = [&](int i, int seed) {
    return i >= 0 && m.params[static_cast<size_t>(i)].name == kParamNames[static_cast<size_t>(seed)];
  };
  const int vc = m.visual_channel(), mc = m.motion_channel();
  if (vc < 0 || m.channels.size() != (mc >= 0 ? 2u : 1u)) return false;
  const ChannelSpec& v = m.channels[static_cast<size_t>(vc)];
  if (v.equalisation != Equalisation::kLead || v.vestibular != Vestibular::kNone || !named(v.gain, kKv) ||
      !named(v.lead, kTL) || !named(v.delay, kTauV))
    return false;
  if (!named(m.omega_nm, kOmegaNm) || !named(m.zeta_nm, kZetaNm)) return false;
  if (mc >= 0) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(mc)];
    if (c.input != ChannelInput::kAcceleration || c.equalisation != Equalisation::kGain ||
        c.vestibular != Vestibular::kCanals || !named(c.gain, kKm) || !named(c.delay, kTauM))
      return false;
  }
  return true;
}

void SeedBoundsFrom(const ModelStructure& m, Bounds* b, pilot::PilotParams* start) {
  auto s = ToArray(*start);
  for (int i = 0; i < kNumParams; ++i) {
    const int j = m.Find(kParamNames[static_cast<size_t>(i)]);
    if (j < 0) continue;
    b->lo[static_cast<size_t>(i)] = m.params[static_cast<size_t>(j)].lo;
    b->hi[static_cast<size_t>(i)] = m.params[static_cast<size_t>(j)].hi;
    s[static_cast<size_t>(i)] = m.params[static_cast<size_t>(j)].start;
  }
  const auto rem = start->remnant;
  *start = FromArray(s);
  start->remnant = rem;
}

std::vector<double> ValuesFromSeed(const ModelStructure& m, const pilot::PilotParams& p) {
  std::vector<double> v = m.Starts();
  auto set = [&](int i, double x) {
    if (i >= 0) v[static_cast<size_t>(i)] = x;
  };
  const int vc = m.visual_channel(), mc = m.motion_channel();
  if (vc >= 0) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(vc)];
    set(c.gain, p.K_v);
    set(c.lead, p.T_L);
    set(c.delay, p.tau_v);
  }
  if (mc >= 0) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(mc)];
    set(c.gain, p.K_m);
    set(c.delay, p.tau_m);
  }
  set(m.omega_nm, p.omega_nm);
  set(m.zeta_nm, p.zeta_nm);
  return v;
}

pilot::PilotParams SeedFromValues(const ModelStructure& m, const std::vector<double>& v) {
  pilot::PilotParams p;
  auto get = [&](int i, double def) { return i >= 0 ? v[static_cast<size_t>(i)] : def; };
  p.K_m = 0.0;
  p.T_L = 0.0;
  const int vc = m.visual_channel(), mc = m.motion_channel();
  if (vc >= 0) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(vc)];
    p.K_v = get(c.gain, p.K_v);
    p.T_L = get(c.lead, 0.0);
    p.tau_v = get(c.delay, p.tau_v);
  }
  if (mc >= 0) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(mc)];
    p.K_m = get(c.gain, 0.0);
    p.tau_m = get(c.delay, p.tau_m);
  } else {
    p.tau_m = 0.0;
  }
  p.omega_nm = get(m.omega_nm, p.omega_nm);
  p.zeta_nm = get(m.zeta_nm, p.zeta_nm);
  return p;
}

std::vector<ParamRow> ParamRows(const Result& r) {
  std::vector<ParamRow> rows;
  if (r.structure) {
    const ModelStructure& m = r.structure->model;
    for (size_t i = 0; i < m.params.size(); ++i)
      rows.push_back(
          {m.params[i].name, pilot::RoleUnit(m.params[i].role), r.structure->values[i], r.structure->std_errors[i]});
    return rows;
  }
  const ParamLayout lay(r.model != ModelKind::kVisual);
  const auto v = ToArray(r.params);
  for (int i : lay.free())
    rows.push_back({kParamNames[static_cast<size_t>(i)], kParamUnits[static_cast<size_t>(i)], v[static_cast<size_t>(i)],
                    r.std_errors[static_cast<size_t>(i)]});
  return rows;
}

// ------------------------------------------------------------ evaluator

namespace {

constexpr double kNonlinearPolishStep = 0.02;  // as the seed's evaluator (identifier.cpp)
constexpr double kNoisePolishFirstStep = 0.01;
// A structure's noise-model refits step at most kNoisePolishRelStep of each
// value (of 0.01 of the range for a value near zero): a lag T_I near its
// lower bound (0.01 of a 10 s range) is far smaller than 0.01 of the range,
// and BOBYQA spent hundreds of evaluations shrinking that step back down.
constexpr double kNoisePolishRelStep = 0.03;

bool IsNonlinear(ParamRole r) {
  return r == ParamRole::kDelay || r == ParamRole::kLag || r == ParamRole::kOmegaNm || r == ParamRole::kZetaNm;
}

// Number of linear coefficients of an equalisation: K; K, K T_L; K,
// K (T_L + T_L2), K T_L T_L2.
int LinearCount(Equalisation e) { return e == Equalisation::kGain ? 1 : e == Equalisation::kDoubleLead ? 3 : 2; }

// Filters x through 1/den(s), den monic of order N (2 or 3), in controllable
// canonical form (states z, z', z''), with the cubic-hold exact
// discretisation from rest at the first sample (channel.h), input scaled by
// b. states[i][k] = b z^(i)(t_k).
template <int N>
void FilterCompanion(const std::array<double, N>& a, double b, double dt, const std::vector<double>& x,
                     std::array<std::vector<double>, 3>* states) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i + 1 < N; ++i) A(i, i + 1) = 1.0;
  for (int i = 0; i < N; ++i) A(N - 1, i) = -a[static_cast<size_t>(i)];
  Eigen::VectorXd B = Eigen::VectorXd::Zero(N);
  B(N - 1) = b;
  const CubicHoldDiscretization d = DiscretizeCubicHold(A, B, dt);
  const Eigen::Matrix<double, N, N> Phi = d.Phi;
  const Eigen::Matrix<double, N, 4> W0 = d.W[0], W1 = d.W[1], W2 = d.W[2];
  const size_t n = x.size();
  double* out[N];
  for (int i = 0; i < N; ++i) {
    (*states)[static_cast<size_t>(i)].resize(n);
    out[i] = (*states)[static_cast<size_t>(i)].data();
    out[i][0] = 0.0;
  }
  using Vec = Eigen::Matrix<double, N, 1>;
  const double* xp = x.data();
  // First interval: the start stencil; then interior stencils; the last
  // interval: the end stencil (as FilterCubicHold).
  Vec s = W0 * Eigen::Vector4d(xp[0], xp[1], xp[2], xp[3]);
  for (int i = 0; i < N; ++i) out[i][1] = s(i);
  // Interior: scalar code on locals (the hot loop of the evaluator).
  double st[N], ph[N][N], w[N][4];
  for (int i = 0; i < N; ++i) {
    st[i] = s(i);
    for (int j = 0; j < N; ++j) ph[i][j] = Phi(i, j);
    for (int j = 0; j < 4; ++j) w[i][j] = W1(i, j);
  }
  for (size_t k = 1; k + 2 < n; ++k) {
    const double x0 = xp[k - 1], x1 = xp[k], x2 = xp[k + 1], x3 = xp[k + 2];
    double nx[N];
    for (int i = 0; i < N; ++i) {
      double v = w[i][0] * x0 + w[i][1] * x1 + w[i][2] * x2 + w[i][3] * x3;
      for (int j = 0; j < N; ++j) v += ph[i][j] * st[j];
      nx[i] = v;
    }
    for (int i = 0; i < N; ++i) {
      st[i] = nx[i];
      out[i][k + 1] = nx[i];
    }
  }
  for (int i = 0; i < N; ++i) s(i) = st[i];
  {
    const size_t k = n - 2;
    s = Phi * s + W2 * Eigen::Vector4d(xp[k - 2], xp[k - 1], xp[k], xp[k + 1]);
    for (int i = 0; i < N; ++i) out[i][k + 1] = s(i);
  }
}

struct ChannelPlan {
  int index = 0;      // channel in the structure
  double sign = 1.0;  // +1 error channel, -1 motion channel
  int lin = 1;        // linear coefficients
  int first_col = 0;  // its first column
  int shift = 0;      // derivative order of its first column in the filter's states
  bool lag = false;
  std::vector<double> w;  // s^a V(s) x, whole record
};

class StructureEvaluator {
 public:
  StructureEvaluator(const Data& d, const ModelStructure& m, bool estimate, size_t window_begin)
      : d_(d), m_(m), estimate_(estimate) {
    n_ = d.e.size();
    wb_ = window_begin;
    nw_ = n_ - wb_;
    int col = 0;
    for (size_t c = 0; c < m.channels.size(); ++c) {
      const ChannelSpec& cs = m.channels[c];
      ChannelPlan p;
      p.index = static_cast<int>(c);
      p.sign = cs.motion() ? -1.0 : 1.0;
      p.lin = LinearCount(cs.equalisation);
      p.lag = cs.lag >= 0;
      const int order = 2 + (p.lag ? 1 : 0);
      const int kmax = p.lin - 1 + cs.derivative();
      const int a = std::max(0, kmax - order);
      p.shift = cs.derivative() - a;
      const std::vector<double>& x = cs.motion() ? d.phi_w : d.e;
      signal::TransferFunction pre = pilot::VestibularTf(cs.vestibular);
      for (int i = 0; i < a; ++i) pre.num.push_back(0.0);
      if (a == 0 && cs.vestibular == Vestibular::kNone)
        p.w = x;
      else
        p.w = FilterCubicHold(pre, d.dt, x);
      p.first_col = col;
      col += p.lin;
      plans_.push_back(std::move(p));
    }
    linear_ = col;
    // Slow modes whose initial state is estimated: each lag (T_I varies)
    // and each vestibular block's slow pole (fixed).
    if (estimate_) {
      for (size_t c = 0; c < m.channels.size(); ++c) {
        const ChannelSpec& cs = m.channels[c];
        if (cs.lag >= 0) nuisance_.push_back({cs.lag, 0.0});
        const double T = pilot::VestibularSlowTimeConstant(cs.vestibular);
        if (T > 0.0) nuisance_.push_back({-1, T});
      }
    }
    p_ = linear_ + static_cast<int>(nuisance_.size());
    cols_.assign(static_cast<size_t>(p_), std::vector<double>(nw_));
    full_.assign(static_cast<size_t>(linear_), std::vector<double>());
    uw_.assign(d.u.begin() + static_cast<long>(wb_), d.u.end());
    double mean = 0.0;
    for (double v : uw_) mean += v;
    mean /= static_cast<double>(nw_);
    uu_ = 0.0;
    var_u_ = 0.0;
    for (double v : uw_) {
      uu_ += v * v;
      var_u_ += (v - mean) * (v - mean);
    }
    var_u_ /= static_cast<double>(nw_);
    // Sign constraints: lead coefficients and motion gains >= 0.
    for (const auto& p : plans_)
      for (int j = 0; j < p.lin; ++j)
        if (j > 0 || p.sign < 0) constrained_.push_back(p.first_col + j);
  }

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
  }

  int p() const { return p_; }
  int linear() const { return linear_; }
  const std::vector<double>& whitening() const { return ar_; }
  size_t nw() const { return nw_; }
  double uu() const { return uu_; }
  double var_u() const { return var_u_; }
  const std::vector<double>& uw() const { return uw_; }
  const std::vector<double>& col(int i) const { return cols_[static_cast<size_t>(i)]; }
  const std::vector<ChannelPlan>& plans() const { return plans_; }
  long evaluations() const { return evaluations_; }

  // Columns over the window at parameter values v (full vector; only the
  // nonlinear entries are read).
  void Compute(const std::vector<double>& v) {
    ++evaluations_;
    const double w = v[static_cast<size_t>(m_.omega_nm)], z = v[static_cast<size_t>(m_.zeta_nm)];
    for (const ChannelPlan& p : plans_) {
      const ChannelSpec& cs = m_.channels[static_cast<size_t>(p.index)];
      // den = s^2 + 2 z w s + w^2 (times (s + 1/T_I) with a lag); gain w^2 (/T_I).
      double g = w * w;
      int order = 2;
      std::array<double, 3> a{w * w, 2.0 * z * w, 0.0};  // a0, a1, a2 of a monic den
      if (p.lag) {
        const double ti = v[static_cast<size_t>(cs.lag)];
        const double r = 1.0 / ti;
        // (s^2 + a1 s + a0)(s + r) = s^3 + (a1 + r) s^2 + (a0 + a1 r) s + a0 r
        a = {w * w * r, w * w + 2.0 * z * w * r, 2.0 * z * w + r};
        g *= r;
        order = 3;
      }
      // Gain and sign enter with the input, so the states are the columns.
      const double b = p.sign * g;
      if (order == 2)
        FilterCompanion<2>({a[0], a[1]}, b, d_.dt, p.w, &states_);
      else
        FilterCompanion<3>(a, b, d_.dt, p.w, &states_);
      const double tau = v[static_cast<size_t>(cs.delay)];
      for (int j = 0; j < p.lin; ++j) {
        const int k = p.shift + j;  // derivative order of this column
        const std::vector<double>* src;
        if (k < order) {
          src = &states_[static_cast<size_t>(k)];
        } else {  // b z^(order) = b w - sum a_i b z^(i)
          tmp_full_.resize(n_);
          for (size_t t = 0; t < n_; ++t) {
            double y = b * p.w[t];
            for (int i = 0; i < order; ++i) y -= a[static_cast<size_t>(i)] * states_[static_cast<size_t>(i)][t];
            tmp_full_[t] = y;
          }
          src = &tmp_full_;
        }
        const std::vector<double>& out = *src;
        Column(out, tau, p.first_col + j);
      }
    }
    for (size_t i = 0; i < nuisance_.size(); ++i) {
      const double T = nuisance_[i].param >= 0 ? v[static_cast<size_t>(nuisance_[i].param)] : nuisance_[i].T;
      tmp_full_.resize(n_);
      // exp(-t_k/T) by its recurrence (relative error ~k eps, 1e-12 over a run).
      const double r = std::exp(-d_.dt / T);
      double g = 1.0;
      for (size_t t = 0; t < n_; ++t, g *= r) tmp_full_[t] = g;
      Column(tmp_full_, 0.0, linear_ + static_cast<int>(i));
    }
  }
  const std::vector<double>& full_column(int i) const { return full_[static_cast<size_t>(i)]; }

  // Least squares of all columns with the sign constraints (active set);
  // theta out (size p), returns the RSS.
  double Project(double* theta) const {
    Eigen::MatrixXd G(p_, p_);
    Eigen::VectorXd g(p_);
    Gram(&G, &g);
    std::vector<bool> fixed(static_cast<size_t>(p_), false);
    Eigen::VectorXd th = Solve(G, g, fixed);
    for (int pass = 0; pass < p_; ++pass) {
      int worst = -1;
      for (int i : constrained_)
        if (!fixed[static_cast<size_t>(i)] && th(i) < 0.0 &&
            (worst < 0 || th(i) * std::sqrt(G(i, i)) < th(worst) * std::sqrt(G(worst, worst))))
          worst = i;
      if (worst < 0) break;
      fixed[static_cast<size_t>(worst)] = true;
      th = Solve(G, g, fixed);
    }
    for (int i = 0; i < p_; ++i) theta[i] = th(i);
    const double rss = uu_ - 2.0 * th.dot(g) + th.dot(G * th);
    if (!std::isfinite(rss)) return uu_;
    return std::max(rss, 0.0);
  }

  // RSS for fixed linear coefficients theta[0, linear); the nuisance
  // coefficients are projected out (least squares) into theta[linear, p).
  double RssFixed(double* theta) const {
    const int q = p_ - linear_;
    res_.resize(nw_);
    for (size_t k = 0; k < nw_; ++k) {
      double y = 0.0;
      for (int i = 0; i < linear_; ++i) y += theta[i] * cols_[static_cast<size_t>(i)][k];
      res_[k] = uw_[k] - y;
    }
    if (q > 0) {
      Eigen::MatrixXd G(q, q);
      Eigen::VectorXd g(q);
      for (int i = 0; i < q; ++i) {
        const auto& ci = cols_[static_cast<size_t>(linear_ + i)];
        double acc = 0.0;
        for (size_t k = 0; k < nw_; ++k) acc += ci[k] * res_[k];
        g(i) = acc;
        for (int j = 0; j <= i; ++j) {
          const auto& cj = cols_[static_cast<size_t>(linear_ + j)];
          double s = 0.0;
          for (size_t k = 0; k < nw_; ++k) s += ci[k] * cj[k];
          G(i, j) = G(j, i) = s;
        }
      }
      const Eigen::VectorXd al = Solve(G, g, std::vector<bool>(static_cast<size_t>(q), false));
      for (int i = 0; i < q; ++i) {
        theta[linear_ + i] = al(i);
        const auto& ci = cols_[static_cast<size_t>(linear_ + i)];
        for (size_t k = 0; k < nw_; ++k) res_[k] -= al(i) * ci[k];
      }
    }
    double rss = 0.0;
    for (double r : res_) rss += r * r;
    return rss;
  }

  double Residual(const double* theta, std::vector<double>* res) const {
    res->resize(nw_);
    double rss = 0.0;
    for (size_t k = 0; k < nw_; ++k) {
      double y = 0.0;
      for (int i = 0; i < p_; ++i) y += theta[i] * cols_[static_cast<size_t>(i)][k];
      (*res)[k] = uw_[k] - y;
      rss += (*res)[k] * (*res)[k];
    }
    return rss;
  }

  // Which nuisance column belongs to which channel (for the VAF split).
  int NuisanceChannel(int i) const {
    const auto& nu = nuisance_[static_cast<size_t>(i)];
    if (nu.param >= 0) return m_.params[static_cast<size_t>(nu.param)].channel;
    int k = 0;
    for (size_t c = 0; c < m_.channels.size(); ++c) {
      const ChannelSpec& cs = m_.channels[c];
      if (cs.lag >= 0 && k++ == i) return static_cast<int>(c);
      if (pilot::VestibularSlowTimeConstant(cs.vestibular) > 0.0 && k++ == i) return static_cast<int>(c);
    }
    return 0;
  }

 private:
  struct Nuisance {
    int param;  // the lag's parameter, or -1 for a fixed T
    double T;
  };

  void Column(const std::vector<double>& z, double tau, int c) {
    double* out = cols_[static_cast<size_t>(c)].data();
    if (ar_.empty()) {
      DelaySamples(z.data(), n_, tau, d_.dt, wb_, n_, out);
      return;
    }
    const size_t q = ar_.size();
    const size_t lead = std::min(q, wb_);
    tmp_.resize(nw_ + q);
    std::fill(tmp_.begin(), tmp_.begin() + static_cast<long>(q - lead), 0.0);
    DelaySamples(z.data(), n_, tau, d_.dt, wb_ - lead, n_, tmp_.data() + (q - lead));
    for (size_t k = 0; k < nw_; ++k) {
      double v = tmp_[k + q];
      for (size_t i = 1; i <= q; ++i) v -= ar_[i - 1] * tmp_[k + q - i];
      out[k] = v;
    }
  }

  // G = C'C and g = C'u over the window, one pass for up to 6 columns.
  template <int P>
  void GramFused(Eigen::MatrixXd* G, Eigen::VectorXd* g) const {
    const double* c[P];
    for (int i = 0; i < P; ++i) c[i] = cols_[static_cast<size_t>(i)].data();
    double s[P][P] = {}, r[P] = {};
    const double* u = uw_.data();
    for (size_t k = 0; k < nw_; ++k) {
      double v[P];
      for (int i = 0; i < P; ++i) v[i] = c[i][k];
      for (int i = 0; i < P; ++i) {
        r[i] += v[i] * u[k];
        for (int j = 0; j <= i; ++j) s[i][j] += v[i] * v[j];
      }
    }
    for (int i = 0; i < P; ++i) {
      (*g)(i) = r[i];
      for (int j = 0; j <= i; ++j) (*G)(i, j) = (*G)(j, i) = s[i][j];
    }
  }

  void Gram(Eigen::MatrixXd* G, Eigen::VectorXd* g) const {
    switch (p_) {
      case 1:
        return GramFused<1>(G, g);
      case 2:
        return GramFused<2>(G, g);
      case 3:
        return GramFused<3>(G, g);
      case 4:
        return GramFused<4>(G, g);
      case 5:
        return GramFused<5>(G, g);
      case 6:
        return GramFused<6>(G, g);
      default:
        break;
    }
    for (int i = 0; i < p_; ++i) {
      const double* ci = cols_[static_cast<size_t>(i)].data();
      double acc = 0.0;
      for (size_t k = 0; k < nw_; ++k) acc += ci[k] * uw_[k];
      (*g)(i) = acc;
      for (int j = 0; j <= i; ++j) {
        const double* cj = cols_[static_cast<size_t>(j)].data();
        double s = 0.0;
        for (size_t k = 0; k < nw_; ++k) s += ci[k] * cj[k];
        (*G)(i, j) = (*G)(j, i) = s;
      }
    }
  }

  // Least squares on the columns not fixed (fixed ones and columns without
  // energy get 0), scaled for conditioning.
  static Eigen::VectorXd Solve(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const std::vector<bool>& fixed) {
    const int p = static_cast<int>(g.size());
    double gmax = 0.0;
    for (int i = 0; i < p; ++i) gmax = std::max(gmax, G(i, i));
    std::vector<int> fr;
    for (int i = 0; i < p; ++i)
      if (!fixed[static_cast<size_t>(i)] && G(i, i) > 1e-14 * gmax && G(i, i) > 0.0) fr.push_back(i);
    const int m = static_cast<int>(fr.size());
    Eigen::VectorXd th = Eigen::VectorXd::Zero(p);
    if (m == 0) return th;
    Eigen::MatrixXd A(m, m);
    Eigen::VectorXd b(m), sc(m);
    for (int i = 0; i < m; ++i) sc(i) = 1.0 / std::sqrt(G(fr[i], fr[i]));
    for (int i = 0; i < m; ++i) {
      b(i) = g(fr[i]) * sc(i);
      for (int j = 0; j < m; ++j) A(i, j) = G(fr[i], fr[j]) * sc(i) * sc(j);
    }
    const Eigen::VectorXd y = A.ldlt().solve(b);
    for (int i = 0; i < m; ++i) th(fr[i]) = std::isfinite(y(i)) ? y(i) * sc(i) : 0.0;
    return th;
  }

  const Data& d_;
  const ModelStructure& m_;
  bool estimate_;
  size_t n_ = 0, wb_ = 0, nw_ = 0;
  int p_ = 0, linear_ = 0;
  std::vector<ChannelPlan> plans_;
  std::vector<Nuisance> nuisance_;
  std::vector<int> constrained_;
  std::array<std::vector<double>, 3> states_;
  std::vector<std::vector<double>> cols_, full_;
  std::vector<double> uw_, ar_, tmp_, tmp_full_;
  mutable std::vector<double> res_;
  double uu_ = 0.0, var_u_ = 0.0;
  long evaluations_ = 0;
};

// The costs over the nonlinear and the full parameter vector.
struct StructureFit {
  StructureFit(StructureEvaluator& e, const ModelStructure& m) : ev(e), model(m) {
    for (size_t i = 0; i < m.params.size(); ++i)
      if (IsNonlinear(m.params[i].role)) {
        nonlinear.push_back(static_cast<int>(i));
        log_scale.push_back(m.params[i].role == ParamRole::kLag);  // lo > 0 (the loader's rule)
      }
    theta.assign(static_cast<size_t>(e.p()), 0.0);
    vp_theta.assign(static_cast<size_t>(e.p()), 0.0);
    base = m.Starts();
    scale = 1.0 / std::max(e.uu(), 1e-300);
  }

  // The nonlinear search space: each delay and Hnm parameter as itself, each
  // lag as log T_I (it spans decades, and its effect scales with 1/T_I: a
  // linear step of 0.02 of the range is larger than a lag near its lower
  // bound, where BOBYQA then crawled for ~500 evaluations).
  std::vector<double> Expand(const std::vector<double>& xn) const {
    std::vector<double> v = base;
    for (size_t i = 0; i < nonlinear.size(); ++i)
      v[static_cast<size_t>(nonlinear[i])] = log_scale[i] ? std::exp(xn[i]) : xn[i];
    return v;
  }
  double VpCost(const std::vector<double>& xn) {
    have_last = false;
    ev.Compute(Expand(xn));
    return ev.Project(vp_theta.data()) * scale;
  }
  // The linear coefficients of the full vector v into theta.
  void LinearFrom(const std::vector<double>& v) {
    for (const ChannelPlan& p : ev.plans()) {
      const ChannelSpec& c = model.channels[static_cast<size_t>(p.index)];
      const double K = v[static_cast<size_t>(c.gain)];
      double* t = theta.data() + p.first_col;
      t[0] = K;
      if (c.equalisation == Equalisation::kLead || c.equalisation == Equalisation::kLagLead)
        t[1] = K * v[static_cast<size_t>(c.lead)];
      if (c.equalisation == Equalisation::kDoubleLead) {
        const double a = v[static_cast<size_t>(c.lead)], b = v[static_cast<size_t>(c.lead2)];
        t[1] = K * (a + b);
        t[2] = K * a * b;
      }
    }
  }
  // The columns depend on the nonlinear parameters only: a point that moves
  // the linear ones alone (the gains, leads) reuses them.
  void ComputeAt(const std::vector<double>& v) {
    bool same = have_last && ev.whitening() == last_ar;
    for (int i : nonlinear)
      if (!same)
        break;
      else if (v[static_cast<size_t>(i)] != last[static_cast<size_t>(i)])
        same = false;
    if (same) return;
    ev.Compute(v);
    last = v;
    last_ar = ev.whitening();
    have_last = true;
  }
  double FullCost(const std::vector<double>& v) {
    ComputeAt(v);
    LinearFrom(v);
    return ev.RssFixed(theta.data()) * scale;
  }
  Objective VpObjective() {
    return [this](const std::vector<double>& x) { return VpCost(x); };
  }
  Objective FullObjective() {
    return [this](const std::vector<double>& x) { return FullCost(x); };
  }

  StructureEvaluator& ev;
  const ModelStructure& model;
  std::vector<int> nonlinear;
  std::vector<bool> log_scale;  // per nonlinear parameter: searched as its log
  std::vector<double> base, theta, vp_theta;
  double scale;
  std::vector<double> last, last_ar;  // the point the columns are at (ComputeAt)
  bool have_last = false;
};

SearchBox FullBox(const ModelStructure& m) {
  SearchBox b;
  for (const auto& p : m.params) {
    b.lo.push_back(p.lo);
    b.hi.push_back(p.hi);
  }
  return b;
}

// Stages 1-2: global search and polish in the nonlinear space, then the
// full polish from the least-squares gains.
std::vector<double> FitWhite(StructureFit& fit, const Options& o, std::vector<double>* first_step) {
  const ModelStructure& m = fit.model;
  const int nn = static_cast<int>(fit.nonlinear.size());
  SearchBox nb;
  std::vector<double> x(static_cast<size_t>(nn));
  for (int i = 0; i < nn; ++i) {
    const ModelParam& p = m.params[static_cast<size_t>(fit.nonlinear[static_cast<size_t>(i)])];
    const bool lg = fit.log_scale[static_cast<size_t>(i)];
    nb.lo.push_back(lg ? std::log(p.lo) : p.lo);
    nb.hi.push_back(lg ? std::log(p.hi) : p.hi);
    x[static_cast<size_t>(i)] = lg ? std::log(p.start) : p.start;
  }
  const Objective f = fit.VpObjective();
  if (o.global_search) x = GlobalSearch(f, nb, {o.global_method, o.max_global_evaluations, o.seed});
  std::vector<double> step(static_cast<size_t>(nn));
  for (int i = 0; i < nn; ++i) step[static_cast<size_t>(i)] = kNonlinearPolishStep * (nb.hi[i] - nb.lo[i]);
  x = Polish(f, nb, x, step, 2000);
  fit.VpCost(x);
  // Full vector from the nonlinear optimum and its gains.
  std::vector<double> v = fit.Expand(x);
  for (const ChannelPlan& p : fit.ev.plans()) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(p.index)];
    const double* t = fit.vp_theta.data() + p.first_col;
    const double K = t[0];
    v[static_cast<size_t>(c.gain)] = K;
    const double inv = std::abs(K) > 1e-300 ? 1.0 / K : 0.0;
    if (c.equalisation == Equalisation::kLead || c.equalisation == Equalisation::kLagLead)
      v[static_cast<size_t>(c.lead)] = t[1] * inv;
    if (c.equalisation == Equalisation::kDoubleLead) {
      const double sum = t[1] * inv, prod = t[2] * inv, disc = sum * sum - 4.0 * prod;
      double a, b;
      if (disc >= 0.0) {
        a = 0.5 * (sum + std::sqrt(disc));
        b = 0.5 * (sum - std::sqrt(disc));
      } else {
        a = b = std::sqrt(std::max(prod, 0.0));
      }
      v[static_cast<size_t>(c.lead)] = a;
      v[static_cast<size_t>(c.lead2)] = b;
    }
  }
  const SearchBox box = FullBox(m);
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::clamp(v[i], box.lo[i], box.hi[i]);
  std::vector<double> fs(v.size());
  for (size_t i = 0; i < v.size(); ++i)
    fs[i] = std::max(1e-4 * (box.hi[i] - box.lo[i]),
                     std::min(1e-3 * std::max(std::abs(v[i]), 1e-3), 0.1 * (box.hi[i] - box.lo[i])));
  *first_step = fs;
  return Polish(fit.FullObjective(), box, v, fs, 3000);
}

std::vector<double> FitNoise(StructureFit& fit, const Options& o, std::vector<double>* v) {
  const SearchBox box = FullBox(fit.model);
  ArRefit refit;
  refit.residual = [&] {
    fit.FullCost(*v);
    std::vector<double> rr;
    fit.ev.Residual(fit.theta.data(), &rr);
    return rr;
  };
  refit.whiten = [&](const std::vector<double>& ar) {
    fit.ev.SetWhitening(ar);
    if (!ar.empty()) fit.scale = 1.0 / std::max(fit.ev.uu(), 1e-300);
  };
  refit.refit = [&](int round) {
    std::vector<double> step(v->size());
    for (size_t i = 0; i < v->size(); ++i) {
      const double range = box.hi[i] - box.lo[i];
      step[i] = std::min((round == 0 ? kNoisePolishFirstStep : 0.001) * range,
                         kNoisePolishRelStep * std::max(std::abs((*v)[i]), 0.01 * range));
    }
    *v = Polish(fit.FullObjective(), box, *v, step, 3000);
  };
  return FitArNoise(o.noise_ar_order, refit);
}

// Likelihood, standard errors, VAFs, remnant and quality of the fit v under
// the noise model ar.
void Evaluate(StructureFit& fit, const Options& o, const Data& data, const std::vector<double>& v,
              const std::vector<double>& ar, const std::vector<double>& first_step, Result* res) {
  StructureEvaluator& ev = fit.ev;
  const ModelStructure& m = fit.model;
  const int np = static_cast<int>(m.params.size());
  ev.SetWhitening(ar);
  res->noise_ar = ar;
  const double cost = fit.FullCost(v);
  (void)cost;
  std::vector<double> resid;
  const double rss = ev.Residual(fit.theta.data(), &resid);
  const double N = static_cast<double>(ev.nw());
  const int nuis = ev.p() - ev.linear();
  res->residual_variance = rss / N;
  res->log_likelihood = -0.5 * N * (std::log(2.0 * std::numbers::pi * res->residual_variance) + 1.0);
  res->num_estimated = np + 1 + nuis + static_cast<int>(ar.size());
  res->aic = 2.0 * res->num_estimated - 2.0 * res->log_likelihood;
  res->bic = res->num_estimated * std::log(N) - 2.0 * res->log_likelihood;

  // Jacobian: central differences in every parameter (nuisance held), and
  // the nuisance columns themselves.
  const std::vector<double> alpha(fit.theta.begin() + ev.linear(), fit.theta.end());
  const size_t nw = ev.nw();
  Eigen::MatrixXd J(static_cast<long>(nw), np + nuis);
  for (int i = 0; i < nuis; ++i)
    for (size_t k = 0; k < nw; ++k) J(static_cast<long>(k), np + i) = ev.col(ev.linear() + i)[k];
  auto model_out = [&](const std::vector<double>& x, std::vector<double>* y) {
    fit.ComputeAt(x);
    fit.LinearFrom(x);
    y->assign(nw, 0.0);
    for (int i = 0; i < ev.linear(); ++i)
      for (size_t k = 0; k < nw; ++k) (*y)[k] += fit.theta[static_cast<size_t>(i)] * ev.col(i)[k];
    for (int i = 0; i < nuis; ++i)
      for (size_t k = 0; k < nw; ++k) (*y)[k] += alpha[static_cast<size_t>(i)] * ev.col(ev.linear() + i)[k];
  };
  std::vector<double> yp, ym;
  for (int i = 0; i < np; ++i) {
    const ParamRole role = m.params[static_cast<size_t>(i)].role;
    const double h = role == ParamRole::kDelay ? 1e-5 : 1e-5 * std::max(std::abs(v[static_cast<size_t>(i)]), 0.1);
    std::vector<double> xp = v, xm = v;
    xp[static_cast<size_t>(i)] += h;
    xm[static_cast<size_t>(i)] -= h;
    model_out(xp, &yp);
    model_out(xm, &ym);
    for (size_t k = 0; k < nw; ++k) J(static_cast<long>(k), i) = (yp[k] - ym[k]) / (2.0 * h);
  }
  const Covariance cov = EstimateCovariance(J, resid, res->residual_variance);
  res->hac_lag = cov.hac_lag;
  Result::StructureEstimate se;
  se.model = m;
  se.values = v;
  se.std_errors.assign(static_cast<size_t>(np), std::numeric_limits<double>::quiet_NaN());
  se.std_errors_white = se.std_errors;
  if (cov.valid)
    for (int i = 0; i < np; ++i) {
      se.std_errors_white[static_cast<size_t>(i)] = std::sqrt(std::max(0.0, cov.white(i, i)));
      se.std_errors[static_cast<size_t>(i)] = std::sqrt(std::max(0.0, cov.sandwich(i, i)));
    }

  // VAFs and remnant on the unwhitened signals at v.
  if (!ar.empty()) ev.SetWhitening({});
  fit.FullCost(v);
  std::vector<double> yv(nw, 0.0), ymo(nw, 0.0);
  for (const ChannelPlan& p : ev.plans()) {
    std::vector<double>& y = m.channels[static_cast<size_t>(p.index)].motion() ? ymo : yv;
    for (int j = 0; j < p.lin; ++j)
      for (size_t k = 0; k < nw; ++k)
        y[k] += fit.theta[static_cast<size_t>(p.first_col + j)] * ev.col(p.first_col + j)[k];
  }
  for (int i = 0; i < nuis; ++i) {
    const int c = ev.NuisanceChannel(i);
    std::vector<double>& y = m.channels[static_cast<size_t>(c)].motion() ? ymo : yv;
    for (size_t k = 0; k < nw; ++k)
      y[k] += fit.theta[static_cast<size_t>(ev.linear() + i)] * ev.col(ev.linear() + i)[k];
  }
  const auto& uw = ev.uw();
  res->vaf_unclipped = ComputeVafs(uw, yv, ymo);
  std::vector<double> rr(nw);
  for (size_t k = 0; k < nw; ++k) rr[k] = uw[k] - yv[k] - ymo[k];
  res->remnant = EstimateRemnant(rr, data.dt, ev.var_u(), data.runs);
  res->vaf = ClipAtZero(res->vaf_unclipped);

  // Bounds and quality flags (quality.h, with the structure's names).
  res->at_bound.clear();
  Quality q;
  q.min_vaf = o.min_vaf;
  for (int i = 0; i < np; ++i) {
    const ModelParam& p = m.params[static_cast<size_t>(i)];
    const double range = p.hi - p.lo, x = v[static_cast<size_t>(i)];
    const double tol = kAtBoundTolRel * range;
    double band = first_step[static_cast<size_t>(i)];
    if (IsNonlinear(p.role)) band = std::max(band, kNonlinearPolishStep * range);
    if (o.noise_ar_order > 0) band = std::max(band, kNoisePolishFirstStep * range);
    band *= 1.0 + 1e-9;
    if (x <= p.lo + tol || x >= p.hi - tol) {
      res->at_bound.push_back(p.name);
      q.at_bound.push_back(p.name);
    } else if (x <= p.lo + band || x >= p.hi - band) {
      q.near_bound.push_back(p.name);
    }
    if (!std::isfinite(se.std_errors[static_cast<size_t>(i)])) q.nonfinite_se.push_back(p.name);
  }
  q.low_vaf = !(res->vaf_unclipped.total >= o.min_vaf);
  res->quality = q;
  res->params = SeedFromValues(m, v);
  res->std_errors.fill(std::numeric_limits<double>::quiet_NaN());
  res->std_errors_white.fill(std::numeric_limits<double>::quiet_NaN());
  res->structure = se;
}

double DfError(const std::vector<FrfPoint>& pts, const ModelStructure& m, const std::vector<double>& v) {
  const int vc = m.visual_channel(), mc = m.motion_channel();
  Response hpm;
  if (mc >= 0) hpm = [&](double w) { return pilot::ChannelResponse(m, mc, v, w); };
  return DescribingFunctionError(
      pts, [&](double w) { return pilot::ChannelResponse(m, vc, v, w); }, hpm);
}

}  // namespace

Result IdentifyStructure(const Data& data, const Options& o, const ModelStructure& model) {
  const auto t_start = std::chrono::steady_clock::now();
  try {
    model.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("identify: ") + e.what());
  }
  const bool motion = model.has_motion();
  const std::string label = data.files.empty() ? std::string("identify") : data.files[0];
  if (motion && !data.motion_present())
    throw InputError(label + ": phi_w is zero throughout, so the motion channel of model " + model.name +
                     " cannot be identified");
  const internal::RecordHandling rh = internal::HandleRecordStart(data, o, motion);
  StructureEvaluator ev(data, model, rh.estimate, rh.cost_begin);
  StructureFit fit(ev, model);
  std::vector<double> first_step;
  std::vector<double> v = fit.model.Starts();
  v = FitWhite(fit, o, &first_step);
  const std::vector<double> v_white = v;
  const std::vector<double> ar = FitNoise(fit, o, &v);

  Result res;
  res.model = motion ? ModelKind::kMultimodal : ModelKind::kVisual;
  res.seed = o.seed;
  res.canal_state_estimated = rh.estimate && ev.p() > ev.linear();
  res.runs = data.runs;
  res.samples = ev.nw();
  res.record_start = rh.start;
  if (rh.estimate && ev.p() > ev.linear())
    res.record_start.reason += "; the slow modes' initial states (lags, vestibular) are estimated";
  res.window_start = data.t0 + static_cast<double>(rh.cost_begin) * data.dt;
  res.window_seconds = static_cast<double>(ev.nw()) * data.dt;
  res.washouts = data.washouts;
  res.model_source = model.source;

  NoiseModelFits fits;
  fits.evaluate = [&](bool white, Result* r) {
    Evaluate(fit, o, data, white ? v_white : v, white ? std::vector<double>{} : ar, first_step, r);
  };
  fits.df_error = [&](const std::vector<FrfPoint>& pts, const Result&, bool white) {
    return DfError(pts, model, white ? v_white : v);
  };
  ChooseNoiseModel(ar, data, o, fits, &res);
  res.evaluations = ev.evaluations();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

ModelOutput SimulateStructure(const Data& data, const ModelStructure& model, const std::vector<double>& v) {
  StructureEvaluator ev(data, model, false, data.window_begin);
  ev.Compute(v);
  StructureFit fit(ev, model);
  fit.LinearFrom(v);
  const size_t n = data.e.size();
  ModelOutput out;
  out.visual.assign(n, 0.0);
  out.motion.assign(n, 0.0);
  out.total.assign(n, 0.0);
  for (const ChannelPlan& p : ev.plans()) {
    std::vector<double>& y = model.channels[static_cast<size_t>(p.index)].motion() ? out.motion : out.visual;
    for (int j = 0; j < p.lin; ++j) {
      const auto& c = ev.full_column(p.first_col + j);
      for (size_t k = 0; k < n; ++k) y[k] += fit.theta[static_cast<size_t>(p.first_col + j)] * c[k];
    }
  }
  for (size_t k = 0; k < n; ++k) out.total[k] = out.visual[k] + out.motion[k];
  return out;
}

namespace internal {

Result IdentifyWithStructure(const Data& data, const Options& o) {
  ModelStructure m = *o.structure;
  std::vector<std::string> notes;
  if (m.has_motion() && !data.motion_present()) {
    const ChannelSpec& c = m.channels[static_cast<size_t>(m.motion_channel())];
    std::string names;
    for (const auto& p : m.params)
      if (p.channel == m.motion_channel()) names += (names.empty() ? "" : ", ") + p.name;
    notes.push_back("motion channel '" + c.name + "' (" + names + ") dropped: phi_w is zero throughout");
    m = m.WithoutMotion();
  }
  Result r;
  if (IsSeedStructure(m) && !o.general_evaluator) {
    Options so = o;
    so.structure.reset();
    so.model = m.has_motion() ? ModelKind::kMultimodal : ModelKind::kVisual;
    pilot::PilotParams start = o.initial.value_or(pilot::PilotParams{});
    SeedBoundsFrom(m, &so.bounds, &start);
    if (!o.global_search) so.initial = start;
    r = Identify(data, so);
    r.model_source = m.source;
  } else {
    r = IdentifyStructure(data, o, m);
  }
  r.notes = notes;
  return r;
}

}  // namespace internal

}  // namespace cybercue::ident
