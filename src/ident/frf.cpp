#include "cybercue/ident/frf.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include "cybercue/error.h"
#include "cybercue/io/number.h"
#include "cybercue/units.h"

namespace cybercue::ident {
namespace {

using C = std::complex<double>;

C Fourier(const std::vector<double>& x, size_t begin, double dt, double omega) {
  C acc = 0.0;
  const C step = std::exp(C(0.0, -omega * dt));
  C rot = 1.0;
  for (size_t k = begin; k < x.size(); ++k) {
    acc += x[k] * rot;
    rot *= step;
    if (((k - begin) & 1023) == 1023) rot /= std::abs(rot);  // keep |rot| = 1
  }
  return acc;
}

// Linear interpolation (extrapolation at the ends) of values v at freqs w.
C Interp(const std::vector<double>& w, const std::vector<C>& v, double at) {
  if (w.size() == 1) return v[0];
  size_t j = 0;
  while (j + 2 < w.size() && w[j + 1] < at) ++j;
  const double a = (at - w[j]) / (w[j + 1] - w[j]);
  return v[j] + a * (v[j + 1] - v[j]);
}

struct Coeffs {
  std::vector<C> e, p, u, f;
};

Coeffs At(const Data& d, const std::vector<double>& f, const std::vector<double>& w) {
  Coeffs c;
  for (double om : w) {
    c.e.push_back(Fourier(d.e, d.window_begin, d.dt, om));
    c.p.push_back(Fourier(d.phi_w, d.window_begin, d.dt, om));
    c.u.push_back(Fourier(d.u, d.window_begin, d.dt, om));
    c.f.push_back(f.empty() ? C(1.0) : Fourier(f, d.window_begin, d.dt, om));
  }
  return c;
}

void Solve(const Coeffs& own, size_t i, const std::vector<double>& w_other, const Coeffs& other, double omega,
           bool motion, FrfPoint* pt) {
  if (!motion) {
    pt->hpv = own.u[i] / own.e[i];
    pt->hpm = C(kNaN, kNaN);
    return;
  }
  std::vector<C> re, rp, ru;
  for (size_t j = 0; j < w_other.size(); ++j) {
    re.push_back(other.e[j] / other.f[j]);
    rp.push_back(other.p[j] / other.f[j]);
    ru.push_back(other.u[j] / other.f[j]);
  }
  const C e2 = Interp(w_other, re, omega), p2 = Interp(w_other, rp, omega), u2 = Interp(w_other, ru, omega);
  // [e1 -p1; e2 -p2] [hpv; hpm] = [u1; u2]
  const C e1 = own.e[i], p1 = own.p[i], u1 = own.u[i];
  const C det = -e1 * p2 + p1 * e2;
  pt->hpv = (-u1 * p2 + p1 * u2) / det;
  pt->hpm = (e1 * u2 - e2 * u1) / det;
}

}  // namespace

std::vector<double> DetectForcingFrequencies(const Data& d, const std::vector<double>& x) {
  std::vector<double> out;
  if (x.empty()) return out;
  const size_t n = x.size() - d.window_begin;
  const double T = static_cast<double>(n) * d.dt;
  std::vector<double> mag(n / 2 + 1, 0.0);
  double mx = 0.0;
  for (size_t b = 1; b <= n / 2; ++b) {
    mag[b] = std::abs(Fourier(x, d.window_begin, d.dt, 2.0 * std::numbers::pi * b / T));
    mx = std::max(mx, mag[b]);
  }
  if (!(mx > 0.0)) return out;
  for (size_t b = 1; b <= n / 2; ++b) {
    const bool peak = mag[b] > 1e-3 * mx && mag[b] >= mag[b - 1] && (b == n / 2 || mag[b] >= mag[b + 1]);
    if (peak) out.push_back(2.0 * std::numbers::pi * b / T);
  }
  return out;
}

std::string WindowStartFlag(double window_start) { return "--window-start " + io::FormatNumber(window_start); }

std::vector<FrfPoint> EstimateFrf(const Data& d, const std::vector<double>& target_omega,
                                  const std::vector<double>& disturbance_omega, const std::string& window_key) {
  const std::string label = d.files.empty() ? std::string("frf") : d.files[0];
  if (target_omega.empty() || disturbance_omega.empty())
    throw InputError(label +
                     ": no forcing table: describing functions need the task's target and "
                     "disturbance frequencies (forcing.target.n, forcing.disturbance.n)");
  std::vector<double> wt = target_omega, wd = disturbance_omega;
  std::sort(wt.begin(), wt.end());
  std::sort(wd.begin(), wd.end());
  // Fourier coefficients at the forcing frequencies are only unbiased when
  // the window holds whole periods of every sine (Table 1's multisines repeat
  // every 81.92 s): a shorter or shifted window leaks and gives wrong
  // describing functions, so refuse it instead of printing them.
  const size_t n = d.e.size() > d.window_begin ? d.e.size() - d.window_begin : 0;
  const double t_begin = d.t0 + static_cast<double>(d.window_begin) * d.dt;
  const double T = static_cast<double>(n) * d.dt;
  std::vector<double> all = wt;
  all.insert(all.end(), wd.begin(), wd.end());
  const double period = ForcingCommonPeriod(all);
  const std::string need =
      period > 0.0 ? "whole periods of the forcing, a multiple of its common period " + io::FormatNumber(period) + " s"
                   : "whole periods of every forcing sine";
  const std::string window = "the window from t = " + io::FormatNumber(t_begin) + " s (" + std::to_string(n) +
                             " samples, " + io::FormatNumber(T) + " s)";
  if (n < kFrfMinSamples)
    throw InputError(label + ": " + window_key + ": " + window + " is too short for describing functions: need " +
                     std::to_string(kFrfMinSamples) + " samples or more, spanning " + need);
  for (double w : all) {
    const double periods = w * T / (2.0 * std::numbers::pi);
    if (std::abs(periods - std::round(periods)) > kFrfPeriodTol)
      throw InputError(label + ": " + window_key + ": " + window + " holds " +
                       io::FormatNumber(periods, io::General(4)) + " periods of the forcing frequency " +
                       io::FormatNumber(w, io::General(4)) + " rad/s; the window must span " + need);
  }
  for (double a : wt)
    for (double b : wd)
      if (std::abs(a - b) < 1e-9)
        throw InputError(label + ": target and disturbance share the frequency " + io::FormatNumber(a) +
                         " rad/s; the two inputs cannot be separated");
  // Runs flown with another forcing table would still give rows at this
  // table's frequencies, silently wrong: over whole periods, the share of a
  // forcing column's variance at the table's lines is 1 (Parseval,
  // var = (2/N^2) sum |X(omega_i)|^2) exactly when it is a multisine there.
  auto check_table = [&](const std::vector<double>& x, const std::vector<double>& table, const char* col,
                         const char* key) {
    if (x.size() != d.e.size()) return;  // no such column
    double mean = 0.0;
    for (size_t k = d.window_begin; k < x.size(); ++k) mean += x[k];
    mean /= static_cast<double>(n);
    double var = 0.0;
    for (size_t k = d.window_begin; k < x.size(); ++k) var += (x[k] - mean) * (x[k] - mean);
    if (!(var > 0.0)) return;  // a forcing function that is off
    double lines = 0.0;
    for (double w : table) lines += std::norm(Fourier(x, d.window_begin, d.dt, w));
    const double share = 2.0 * lines / static_cast<double>(n) / var;
    if (share < kFrfForcingShare)
      throw InputError(label + ": " + io::FormatNumber(std::round(share * 1000.0) / 10.0) + " % of column " + col +
                       "'s variance is at the task's " + key +
                       " frequencies: the runs were flown with another forcing; give the experiment "
                       "config they were flown with (--config)");
  };
  check_table(d.ft, wt, "ft", "forcing.target");
  check_table(d.fd, wd, "fd", "forcing.disturbance");
  const bool motion = d.motion_present();
  const Coeffs ct = At(d, d.ft, wt), cd = At(d, d.fd, wd);
  std::vector<FrfPoint> pts;
  for (size_t i = 0; i < wt.size(); ++i) {
    FrfPoint p;
    p.omega = wt[i];
    p.target = true;
    Solve(ct, i, wd, cd, wt[i], motion, &p);
    pts.push_back(p);
  }
  for (size_t i = 0; i < wd.size(); ++i) {
    FrfPoint p;
    p.omega = wd[i];
    p.target = false;
    Solve(cd, i, wt, ct, wd[i], motion, &p);
    pts.push_back(p);
  }
  std::sort(pts.begin(), pts.end(), [](const FrfPoint& a, const FrfPoint& b) { return a.omega < b.omega; });
  return pts;
}

Options FrfOptions(const std::vector<RunSignals>& runs, const task::TaskParams& task,
                   std::optional<double> window_start, std::string* window_key) {
  Options o;
  o.min_window_samples = 64;
  if (window_start) {
    o.window_start = *window_start;
    o.window_start_explicit = true;
    *window_key = WindowStartFlag(*window_start);
    return o;
  }
  if (runs.empty()) throw InputError("frf: no runs given");
  const RunSignals& r = runs[0];
  if (r.t.size() < 2) throw InputError(r.name + ": too few samples: " + std::to_string(r.t.size()) + " rows");
  // The window is the run's last measurement_window_s, at the run's own rate.
  const double dt = r.t[1] - r.t[0];
  const long long nw = dt > 0.0 ? std::llround(task.window / dt) : 0;
  if (nw < 1 || static_cast<long long>(r.t.size()) < nw)
    throw InputError(r.name + ": " + std::to_string(r.t.size()) + " samples, fewer than the " + std::to_string(nw) +
                     " of the measurement window (measurement_window_s: " + io::FormatNumber(task.window) +
                     "); give --window-start");
  o.window_start = r.t[r.t.size() - static_cast<size_t>(nw)];
  *window_key = "measurement_window_s " + io::FormatNumber(task.window) + " (the run's last " +
                io::FormatNumber(task.window) + " s, from t = " + io::FormatNumber(o.window_start) + " s)";
  return o;
}

std::vector<FrfPoint> TaskFrf(const std::vector<RunSignals>& runs, const task::TaskParams& task,
                              std::optional<double> window_start) {
  std::string key;
  const Options o = FrfOptions(runs, task, window_start, &key);
  const Data d = PrepareData(runs, o);
  return EstimateFrf(d, task.target.omega, task.disturbance.omega, key);
}

namespace {
// The CSV with model_* columns from hpv(omega), hpm(omega) when `model`.
std::string FrfCsvWith(const std::vector<FrfPoint>& pts, bool model, const std::function<C(double)>& hpv,
                       const std::function<C(double)>& hpm) {
  std::ostringstream os;
  os.precision(10);
  auto cols = [&](const std::string& pre) {
    return pre + "hpv_re," + pre + "hpv_im," + pre + "hpv_mag," + pre + "hpv_phase_deg," + pre + "hpm_re," + pre +
           "hpm_im," + pre + "hpm_mag," + pre + "hpm_phase_deg";
  };
  os << "omega,target," << cols("");
  if (model) os << "," << cols("model_");
  os << "\n";
  auto put = [&](C h) {
    if (!std::isfinite(h.real())) {
      os << ",nan,nan,nan,nan";
      return;
    }
    os << "," << h.real() << "," << h.imag() << "," << std::abs(h) << "," << std::arg(h) * 180.0 / std::numbers::pi;
  };
  for (const auto& p : pts) {
    os << p.omega << "," << (p.target ? 1 : 0);
    put(p.hpv);
    put(p.hpm);
    if (model) {
      put(hpv(p.omega));
      put(hpm(p.omega));
    }
    os << "\n";
  }
  return os.str();
}
}  // namespace

std::string FrfCsv(const std::vector<FrfPoint>& pts, const pilot::PilotParams* model, bool model_has_motion) {
  return FrfCsvWith(
      pts, model != nullptr, [&](double w) { return pilot::Hpv(*model, w); },
      [&](double w) { return model_has_motion ? pilot::Hpm(*model, w) : C(kNaN, kNaN); });
}

std::string FrfCsv(const std::vector<FrfPoint>& pts, const pilot::ModelStructure& m, const std::vector<double>& v) {
  const int vc = m.visual_channel(), mc = m.motion_channel();
  return FrfCsvWith(
      pts, true, [&](double w) { return pilot::ChannelResponse(m, vc, v, w); },
      [&](double w) { return mc >= 0 ? pilot::ChannelResponse(m, mc, v, w) : C(kNaN, kNaN); });
}

}  // namespace cybercue::ident
