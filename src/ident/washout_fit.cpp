#include "cybercue/ident/washout_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cybercue/error.h"
#include "cybercue/io/number.h"

namespace cybercue::ident {
namespace {}  // namespace

WashoutEstimate EstimateWashout(const std::vector<double>& phi, const std::vector<double>& phi_w, double dt) {
  WashoutEstimate w;
  const size_t n = std::min(phi.size(), phi_w.size());
  double amp = 0.0, amp_phi = 0.0;
  for (size_t k = 0; k < n; ++k) {
    amp = std::max(amp, std::abs(phi_w[k]));
    amp_phi = std::max(amp_phi, std::abs(phi[k]));
  }
  // phi_w zero throughout (to rounding of the recorded phi): no motion.
  if (n < 3 || amp <= 1e-9 * std::max(amp_phi, 1e-300) || amp == 0.0) {
    w.K = 0.0;
    w.omega = std::numeric_limits<double>::quiet_NaN();
    return w;
  }
  // Normal equations of y = K a + omega b with a = phi - phi_0,
  // b = -int phi_w, y = phi_w - phi_w0.
  double saa = 0, sab = 0, sbb = 0, say = 0, sby = 0, syy = 0;
  double integral = 0.0;
  for (size_t k = 0; k < n; ++k) {
    if (k > 0) integral += 0.5 * dt * (phi_w[k - 1] + phi_w[k]);
    const double a = phi[k] - phi[0], b = -integral, y = phi_w[k] - phi_w[0];
    saa += a * a;
    sab += a * b;
    sbb += b * b;
    say += a * y;
    sby += b * y;
    syy += y * y;
  }
  const double det = saa * sbb - sab * sab;
  if (!(std::abs(det) > 1e-12 * saa * sbb) || !(sbb > 0.0)) {
    // omega not identifiable (phi_w proportional to phi): K alone.
    w.K = saa > 0 ? say / saa : 0.0;
    w.omega = 0.0;
  } else {
    w.K = (say * sbb - sby * sab) / det;
    w.omega = (saa * sby - sab * say) / det;
  }
  const double rss =
      syy - 2.0 * (w.K * say + w.omega * sby) + w.K * w.K * saa + 2.0 * w.K * w.omega * sab + w.omega * w.omega * sbb;
  w.rms_fit = std::sqrt(std::max(0.0, rss) / static_cast<double>(n));
  return w;
}

bool SameWashout(const WashoutEstimate& a, const WashoutEstimate& b) {
  if (a.no_motion() || b.no_motion()) return a.no_motion() && b.no_motion();
  const double km = std::max(std::abs(a.K), std::abs(b.K));
  if (std::abs(a.K - b.K) > kWashoutTolKAbs + kWashoutTolKRel * km) return false;
  const double wm = std::max(std::abs(a.omega), std::abs(b.omega));
  return std::abs(a.omega - b.omega) <= kWashoutTolOmegaAbs + kWashoutTolOmegaRel * wm;
}

std::string DescribeWashout(const WashoutEstimate& w) {
  if (w.no_motion()) return "no motion";
  return "K " + io::FormatNumber(w.K, io::General(3)) + ", omega " + io::FormatNumber(w.omega, io::General(3)) +
         " rad/s";
}

void CheckSameWashout(const std::vector<std::string>& names, const std::vector<WashoutEstimate>& est) {
  for (size_t i = 1; i < est.size(); ++i)
    if (!SameWashout(est[0], est[i]))
      throw InputError("runs " + names[0] + " (" + DescribeWashout(est[0]) + ") and " + names[i] + " (" +
                       DescribeWashout(est[i]) +
                       ") were flown with different washouts (Eq. (1), fitted to phi and phi_w); "
                       "average runs of one condition only");
}

}  // namespace cybercue::ident
