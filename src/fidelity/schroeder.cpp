#include "cybercue/fidelity/schroeder.h"

#include <cmath>
#include <numbers>

namespace cybercue::fidelity {

bool InsidePolygon(const std::vector<std::pair<double, double>>& poly, double x, double y) {
  constexpr double kEdgeTol = 1e-12;
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto [xi, yi] = poly[i];
    const auto [xj, yj] = poly[j];
    // On-edge test.
    const double cross = (xj - xi) * (y - yi) - (yj - yi) * (x - xi);
    if (std::abs(cross) < kEdgeTol && x >= std::min(xi, xj) - kEdgeTol && x <= std::max(xi, xj) + kEdgeTol &&
        y >= std::min(yi, yj) - kEdgeTol && y <= std::max(yi, yj) + kEdgeTol)
      return true;
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

CriterionPoint Evaluate(const SchroederCriterion& c, const washout::Condition& cond) {
  CriterionPoint p;
  const double w = c.frequency;
  if (std::isinf(cond.omega)) {
    p.gain = 0.0;
    p.phase_deg = 90.0;
  } else {
    p.gain = cond.K * w / std::hypot(w, cond.omega);
    p.phase_deg = 90.0 - std::atan2(w, cond.omega) * 180.0 / std::numbers::pi;
  }
  p.region = c.fallback;
  for (const auto& r : c.regions)
    if (InsidePolygon(r.polygon, p.gain, p.phase_deg)) {
      p.region = r.name;
      break;
    }
  return p;
}

}  // namespace cybercue::fidelity
