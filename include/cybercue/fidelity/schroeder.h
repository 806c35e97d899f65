#pragma once
// Schroeder's (1999) rotational motion-fidelity criterion (seed Fig. 6): the
// gain and phase error of the washout at one frequency (1 rad/s), and the
// fidelity region the point falls in. The region polygons are data
// (config/criteria/schroeder-roll.yaml, loaded by config/criterion_file.h),
// not code.
#include <string>
#include <vector>

#include "cybercue/washout/roll_washout.h"

namespace cybercue::fidelity {

struct Region {
  std::string name;
  std::vector<std::pair<double, double>> polygon;  // (gain, phase_deg) vertices
};

struct SchroederCriterion {
  double frequency = 1.0;  // rad/s
  std::vector<Region> regions;
  std::string fallback = "low";
};

struct CriterionPoint {
  double gain = 0.0;       // |Hw(j w)|
  double phase_deg = 0.0;  // phase lead of Hw(j w), deg (the "phase error")
  std::string region;
};

// Gain and phase of K s/(s+omega) at w, with the limits of the special cases
// (omega = 0: phase 0; omega = inf: gain 0, phase 90 deg).
CriterionPoint Evaluate(const SchroederCriterion& c, const washout::Condition& cond);

// Point-in-polygon (boundary points count as inside).
bool InsidePolygon(const std::vector<std::pair<double, double>>& poly, double x, double y);

}  // namespace cybercue::fidelity
