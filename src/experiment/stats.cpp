#include "cybercue/experiment/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cybercue/units.h"

namespace cybercue::experiment {
namespace {

// Continued fraction for I_x(a, b) (Numerical Recipes 6.4, modified Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxIter = 1000;
  constexpr double kEps = 1e-15;
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIter; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) return kNaN;
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  const double ln_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(ln_front);
  // Use the continued fraction where it converges fast, symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTCdf(double t, double df) {
  if (std::isnan(t) || !(df > 0.0)) return kNaN;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  // P(|T| > |t|) = I_{df/(df+t^2)}(df/2, 1/2).
  const double tail = 0.5 * RegularizedIncompleteBeta(0.5 * df, 0.5, df / (df + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0) || !(df > 0.0)) return kNaN;
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, df);
  // Bracket, then bisect on the upper tail (monotone, well conditioned).
  const double target = 1.0 - p;  // upper tail probability
  auto upper = [df](double t) { return 0.5 * RegularizedIncompleteBeta(0.5 * df, 0.5, df / (df + t * t)); };
  double lo = 0.0, hi = 1.0;
  while (upper(hi) > target && hi < 1e300) hi *= 2.0;
  for (int i = 0; i < 400 && hi - lo > 1e-15 * std::max(1.0, hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    if (upper(mid) > target)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double FSurvival(double f, double df1, double df2) {
  if (std::isnan(f) || !(df1 > 0.0) || !(df2 > 0.0)) return kNaN;
  if (f <= 0.0) return 1.0;
  if (std::isinf(f)) return 0.0;
  return RegularizedIncompleteBeta(0.5 * df2, 0.5 * df1, df2 / (df2 + df1 * f));
}

MeanCi MeanConfidence(const std::vector<double>& x, double level) {
  MeanCi r;
  double sum = 0.0;
  for (double v : x)
    if (!std::isnan(v)) {
      sum += v;
      ++r.n;
    }
  if (r.n == 0) {
    r.mean = r.sd = r.lo = r.hi = r.half_width = kNaN;
    return r;
  }
  r.mean = sum / r.n;
  if (r.n < 2) {
    r.sd = r.lo = r.hi = r.half_width = kNaN;
    return r;
  }
  double ss = 0.0;
  for (double v : x)
    if (!std::isnan(v)) ss += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(ss / (r.n - 1));
  const double q = StudentTQuantile(1.0 - 0.5 * (1.0 - level), r.n - 1);
  r.half_width = q * r.sd / std::sqrt(static_cast<double>(r.n));
  r.lo = r.mean - r.half_width;
  r.hi = r.mean + r.half_width;
  return r;
}

Anova RepeatedMeasuresAnova(const std::vector<std::vector<double>>& y) {
  const size_t n = y.size();
  if (n < 2) throw std::invalid_argument("repeated-measures ANOVA: needs >= 2 subjects");
  const size_t k = y[0].size();
  if (k < 2) throw std::invalid_argument("repeated-measures ANOVA: needs >= 2 conditions");
  double grand = 0.0;
  for (const auto& row : y) {
    if (row.size() != k) throw std::invalid_argument("repeated-measures ANOVA: ragged data");
    for (double v : row) {
      if (!std::isfinite(v)) throw std::invalid_argument("repeated-measures ANOVA: non-finite value");
      grand += v;
    }
  }
  grand /= static_cast<double>(n * k);
  double ss_total = 0.0, ss_subj = 0.0, ss_cond = 0.0;
  for (const auto& row : y) {
    double m = 0.0;
    for (double v : row) {
      m += v;
      ss_total += (v - grand) * (v - grand);
    }
    m /= static_cast<double>(k);
    ss_subj += static_cast<double>(k) * (m - grand) * (m - grand);
  }
  for (size_t j = 0; j < k; ++j) {
    double m = 0.0;
    for (size_t i = 0; i < n; ++i) m += y[i][j];
    m /= static_cast<double>(n);
    ss_cond += static_cast<double>(n) * (m - grand) * (m - grand);
  }
  Anova a;
  a.subjects = static_cast<int>(n);
  a.conditions = static_cast<int>(k);
  a.ss_conditions = ss_cond;
  a.ss_subjects = ss_subj;
  a.ss_error = std::max(0.0, ss_total - ss_cond - ss_subj);
  a.df1 = static_cast<double>(k - 1);
  a.df2 = static_cast<double>((k - 1) * (n - 1));
  const double ms_err = a.ss_error / a.df2;
  const double ms_cond = ss_cond / a.df1;
  if (ms_err > 0.0) {
    a.F = ms_cond / ms_err;
    a.p = FSurvival(a.F, a.df1, a.df2);
  } else {
    a.F = ms_cond > 0.0 ? std::numeric_limits<double>::infinity() : kNaN;
    a.p = ms_cond > 0.0 ? 0.0 : kNaN;
  }
  return a;
}

PairedT PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("paired t-test: unequal lengths");
  std::vector<double> d;
  for (size_t i = 0; i < a.size(); ++i)
    if (!std::isnan(a[i]) && !std::isnan(b[i])) d.push_back(a[i] - b[i]);
  PairedT r;
  r.n = static_cast<int>(d.size());
  if (r.n == 0) {
    r.mean_difference = r.t = r.df = r.p = kNaN;
    return r;
  }
  double m = 0.0;
  for (double v : d) m += v;
  m /= r.n;
  r.mean_difference = m;
  r.df = r.n - 1;
  double ss = 0.0;
  for (double v : d) ss += (v - m) * (v - m);
  if (r.n < 2 || ss == 0.0) {
    r.t = r.p = kNaN;
    return r;
  }
  const double se = std::sqrt(ss / (r.n - 1) / r.n);
  r.t = m / se;
  // Two-sided p = I_{df/(df+t^2)}(df/2, 1/2), computed directly (no 1 - cdf
  // cancellation for small p).
  r.p = RegularizedIncompleteBeta(0.5 * r.df, 0.5, r.df / (r.df + r.t * r.t));
  return r;
}

double Bonferroni(double p, int comparisons) {
  if (std::isnan(p)) return p;
  return std::min(1.0, p * comparisons);
}

}  // namespace cybercue::experiment
