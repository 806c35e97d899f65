#include "cybercue/ident/quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cybercue::ident {

bool Quality::flagged() const { return !at_bound.empty() || !near_bound.empty() || !nonfinite_se.empty() || low_vaf; }

std::vector<std::string> Quality::Reasons() const {
  std::vector<std::string> out;
  for (const auto& p : at_bound) out.push_back(p + " at a bound");
  for (const auto& p : near_bound) out.push_back(p + " within one first polish step of a bound");
  for (const auto& p : nonfinite_se) out.push_back("standard error of " + p + " not finite");
  if (low_vaf) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "total VAF below %g %%", min_vaf);
    out.emplace_back(buf);
  }
  return out;
}

Quality AssessQuality(const QualityInputs& in) {
  Quality q;
  q.min_vaf = in.min_vaf;
  for (int p : in.layout.free()) {
    const auto i = static_cast<size_t>(p);
    const double range = in.hi[i] - in.lo[i];
    const double tol = kAtBoundTolRel * range;
    const double v = in.value[i];
    const double band = in.first_step[i] * (1.0 + 1e-9);
    if (v <= in.lo[i] + tol || v >= in.hi[i] - tol) {  // the test of Result::at_bound
      q.at_bound.emplace_back(kParamNames[i]);
    } else if (in.first_step[i] > 0.0 && (v <= in.lo[i] + band || v >= in.hi[i] - band)) {
      // The band includes bound + step itself, where BOBYQA puts a start that
      // lies within one step of the bound.
      q.near_bound.emplace_back(kParamNames[i]);
    }
    if (!std::isfinite(in.std_error[i])) q.nonfinite_se.emplace_back(kParamNames[i]);
  }
  // NaN VAF (no variance to explain) is low too.
  q.low_vaf = !(in.vaf_total_unclipped >= in.min_vaf);
  return q;
}

}  // namespace cybercue::ident
