#include "cybercue/pilot/loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "cybercue/units.h"

namespace cybercue::pilot {
namespace {

using cd = std::complex<double>;
constexpr double kMaxStep = 0.3;         // rad, largest phase increment between traced points
constexpr int kMaxDepth = 40;            // subdivision depth limit
constexpr int kBisect = 80;              // bisection iterations (log w)
constexpr double kNyquistEndGain = 0.5;  // trace until |H_ol| stays below this

cd Zoh(double w, double T) {
  if (!(T > 0.0) || w == 0.0) return {1.0, 0.0};
  const cd sT(0.0, w * T);
  return (1.0 - std::exp(-sT)) / sT;
}

cd Hw(const washout::Condition& c, double w) { return signal::FrequencyResponse(washout::RollWashoutTf(c), w); }

// Trailing zero coefficients (roots at s = 0) of a descending polynomial.
int ZerosAtOrigin(const std::vector<double>& p) {
  int n = 0;
  for (auto it = p.rbegin(); it != p.rend() && *it == 0.0 && std::next(it) != p.rend(); ++it) ++n;
  return n;
}

// Roots of a descending polynomial with no root at 0 (companion matrix).
std::vector<cd> Roots(std::vector<double> p) {
  while (!p.empty() && p.front() == 0.0) p.erase(p.begin());
  const int n = static_cast<int>(p.size()) - 1;
  if (n <= 0) return {};
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) c(0, j) = -p[static_cast<size_t>(j + 1)] / p[0];
  for (int i = 1; i < n; ++i) c(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(c, false);
  std::vector<cd> r;
  for (int i = 0; i < n; ++i) r.push_back(es.eigenvalues()(i));
  return r;
}

struct Point {
  double w;
  cd L;
  double phase;   // unwrapped arg L, rad
  double fphase;  // unwrapped arg (1 + L), rad
};

double Incr(cd a, cd b) { return std::arg(b / a); }  // principal arg change a -> b

// Traces f on [w0, w1] (log spaced, refined so that no phase step of L or
// 1 + L exceeds kMaxStep) and appends to pts (pts must hold the start point).
void TraceTo(const std::function<cd(double)>& f, double w1, std::vector<Point>* pts, int depth) {
  const Point a = pts->back();
  const cd L1 = f(w1);
  const double dp = Incr(a.L, L1), df = Incr(1.0 + a.L, 1.0 + L1);
  if ((std::abs(dp) > kMaxStep || std::abs(df) > kMaxStep) && depth < kMaxDepth) {
    const double wm = std::sqrt(a.w * w1);
    TraceTo(f, wm, pts, depth + 1);
    TraceTo(f, w1, pts, depth + 1);
    return;
  }
  pts->push_back({w1, L1, a.phase + dp, a.fphase + df});
}

struct Trace {
  std::vector<Point> pts;
};

Trace TraceLoop(const std::function<cd(double)>& f, int q, const LoopOptions& opt) {
  Trace tr;
  const cd L0 = f(opt.w_min);
  // Branch of the start phase nearest the integrator asymptote -q 90 deg.
  const double ref = -q * kPi / 2.0;
  double ph = std::arg(L0);
  while (ph - ref > kPi) ph -= 2.0 * kPi;
  while (ph - ref < -kPi) ph += 2.0 * kPi;
  double fph = std::arg(1.0 + L0);
  if (q >= 1) {  // 1 + L ~ L near 0: same branch so the Nyquist count starts right
    fph = ph + Incr(L0, 1.0 + L0);
  }
  tr.pts.push_back({opt.w_min, L0, ph, fph});
  double w_end = opt.w_max;
  while (std::abs(f(w_end)) >= kNyquistEndGain && w_end < 1e7) w_end *= 10.0;
  const int n = std::max(2, static_cast<int>(std::ceil(std::log10(w_end / opt.w_min) * opt.points_per_decade)));
  const double r = std::pow(w_end / opt.w_min, 1.0 / n);
  double w = opt.w_min;
  for (int i = 1; i <= n; ++i) {
    w = (i == n) ? w_end : w * r;
    TraceTo(f, w, &tr.pts, 0);
  }
  return tr;
}

LoopMargins Margins(const std::function<cd(double)>& f, const Trace& tr) {
  LoopMargins m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  m.crossover = nan;
  m.phase_margin_deg = nan;
  m.phase_crossover = inf;
  m.gain_margin_db = inf;
  const auto& p = tr.pts;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const double g0 = std::log(std::abs(p[i].L)), g1 = std::log(std::abs(p[i + 1].L));
    if ((g0 > 0.0) != (g1 > 0.0)) {
      double lo = std::log(p[i].w), hi = std::log(p[i + 1].w);
      for (int it = 0; it < kBisect; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double gm = std::log(std::abs(f(std::exp(mid))));
        if ((gm > 0.0) == (g0 > 0.0))
          lo = mid;
        else
          hi = mid;
      }
      const double wc = std::exp(0.5 * (lo + hi));
      m.crossings.push_back(wc);
      m.crossover = wc;
      m.phase_margin_deg = 180.0 + (p[i].phase + Incr(p[i].L, f(wc))) * kRadToDeg;
    }
    if (std::isinf(m.phase_crossover) && p[i].phase > -kPi && p[i + 1].phase <= -kPi) {
      double lo = std::log(p[i].w), hi = std::log(p[i + 1].w);
      for (int it = 0; it < kBisect; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double ph = p[i].phase + Incr(p[i].L, f(std::exp(mid)));
        if (ph > -kPi)
          lo = mid;
        else
          hi = mid;
      }
      m.phase_crossover = std::exp(0.5 * (lo + hi));
      m.gain_margin_db = -20.0 * std::log10(std::abs(f(m.phase_crossover)));
    }
  }
  return m;
}

}  // namespace

std::complex<double> DisturbanceOpenLoop(const PilotParams& p, const signal::TransferFunction& hc,
                                         const washout::Condition& c, double w, double hold_dt) {
  const cd h = signal::FrequencyResponse(hc, w) * Zoh(w, hold_dt);
  return h * (Hpv(p, w) + Hpm(p, w) * Hw(c, w));
}

std::complex<double> TargetOpenLoop(const PilotParams& p, const signal::TransferFunction& hc,
                                    const washout::Condition& c, double w, double hold_dt) {
  const cd h = signal::FrequencyResponse(hc, w) * Zoh(w, hold_dt);
  return h * Hpv(p, w) / (1.0 + h * Hpm(p, w) * Hw(c, w));
}

namespace {

// The analysis for open loops fd, ft of the aircraft hc (its poles give P, q).
LoopFigures AnalyzeOpenLoops(const std::function<cd(double)>& fd, const std::function<cd(double)>& ft,
                             const signal::TransferFunction& hc, const LoopOptions& opt) {
  signal::ValidateTransferFunction(hc);
  if (!(opt.w_min > 0.0) || !(opt.w_max > opt.w_min) || opt.points_per_decade < 1)
    throw std::invalid_argument("AnalyzeLoop: bad frequency grid");
  // Open-loop poles: the aircraft's (pilot and washout are stable).
  const int q = std::max(0, ZerosAtOrigin(hc.den) - ZerosAtOrigin(hc.num));
  std::vector<double> den(hc.den.begin(), hc.den.end() - ZerosAtOrigin(hc.den));
  int P = 0;
  for (const cd& r : Roots(den)) {
    const double tol = 1e-9 * std::max(1.0, std::abs(r));
    if (std::abs(r.real()) <= tol)
      throw std::invalid_argument("AnalyzeLoop: aircraft has a pole on the imaginary axis at " +
                                  std::to_string(r.imag()) + "j; not supported");
    if (r.real() > 0.0) ++P;
  }

  const Trace td = TraceLoop(fd, q, opt);
  const Trace tt = TraceLoop(ft, q, opt);

  LoopFigures out;
  out.disturbance = Margins(fd, td);
  out.target = Margins(ft, tt);
  // Nyquist count on the disturbance loop.
  const double dArg = td.pts.back().fphase - td.pts.front().fphase;
  // w_min stands in for 0+ (arg(1 + L) is flat there: L ~ c s^-q); the
  // conjugate half doubles dArg; the indentation adds -q pi.
  const double total = 2.0 * dArg - q * kPi;
  out.rhp_closed_loop_poles = P - static_cast<int>(std::lround(total / (2.0 * kPi)));
  out.stable = out.rhp_closed_loop_poles == 0;
  return out;
}

}  // namespace

LoopFigures AnalyzeLoop(const PilotParams& p, const signal::TransferFunction& hc, const washout::Condition& c,
                        const LoopOptions& opt) {
  auto fd = [&](double w) { return DisturbanceOpenLoop(p, hc, c, w, opt.hold_dt); };
  auto ft = [&](double w) { return TargetOpenLoop(p, hc, c, w, opt.hold_dt); };
  return AnalyzeOpenLoops(fd, ft, hc, opt);
}

LoopFigures AnalyzeLoop(const ModelStructure& m, const std::vector<double>& v, const signal::TransferFunction& hc,
                        const washout::Condition& c, const LoopOptions& opt) {
  m.Validate();
  const int vc = m.visual_channel(), mc = m.motion_channel();
  auto hpv = [&](double w) { return ChannelResponse(m, vc, v, w); };
  auto hpm = [&](double w) { return mc >= 0 ? ChannelResponse(m, mc, v, w) : cd(0.0, 0.0); };
  auto fd = [&](double w) {
    const cd h = signal::FrequencyResponse(hc, w) * Zoh(w, opt.hold_dt);
    return h * (hpv(w) + hpm(w) * Hw(c, w));
  };
  auto ft = [&](double w) {
    const cd h = signal::FrequencyResponse(hc, w) * Zoh(w, opt.hold_dt);
    return h * hpv(w) / (1.0 + h * hpm(w) * Hw(c, w));
  };
  return AnalyzeOpenLoops(fd, ft, hc, opt);
}

}  // namespace cybercue::pilot
