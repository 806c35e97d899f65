#include "cybercue/session/asymptote.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cybercue::session {

double SpreadPct(const std::vector<double>& scores, int last) {
  if (last < 1 || static_cast<int>(scores.size()) < last) return std::numeric_limits<double>::quiet_NaN();
  const auto b = scores.end() - last;
  const auto [mn, mx] = std::minmax_element(b, scores.end());
  double sum = 0;
  for (auto it = b; it != scores.end(); ++it) sum += *it;
  const double mean = sum / last;
  if (!(mean > 0) || !std::isfinite(mean)) return std::numeric_limits<double>::quiet_NaN();
  return (*mx - *mn) / mean * 100.0;
}

bool AsymptoteReached(const std::vector<double>& scores, int last, double change_pct) {
  const double s = SpreadPct(scores, last);
  return std::isfinite(s) && s < change_pct;
}

bool TrainingDone(const std::vector<double>& scores, const TrainingRule& r) {
  const int n = static_cast<int>(scores.size());
  if (n >= r.max_runs) return true;
  return n >= r.min_runs && AsymptoteReached(scores, r.last, r.change_pct);
}

}  // namespace cybercue::session
