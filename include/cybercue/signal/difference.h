#pragma once
// The derivative of a sampled signal by central differences, for offline
// analysis of recorded or simulated series (allocates):
//   d[k] = (x[k+1] - x[k-1]) / (2 dt),  one-sided at the ends,
// exact for a quadratic inside, for a line everywhere. Units: x's per s.
#include <cstddef>
#include <vector>

namespace cybercue::signal {

// x sampled every dt (s, > 0); all zeros when x has fewer than two samples.
inline std::vector<double> CentralDifference(const std::vector<double>& x, double dt) {
  const size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (x[1] - x[0]) / dt;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  for (size_t k = 1; k + 1 < n; ++k) d[k] = (x[k + 1] - x[k - 1]) / (2.0 * dt);
  return d;
}

}  // namespace cybercue::signal
