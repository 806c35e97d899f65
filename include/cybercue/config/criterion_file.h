#pragma once
// Loading a fidelity criterion file (config/criteria/*.yaml):
//   frequency_rad_s: 1.0                   # rad/s, > 0
//   regions: [{name, polygon: [[gain, phase_deg], ...]}]  # >= 3 vertices each
//   fallback: low                          # region of a point in no polygon
// Unknown keys are errors.
#include <string>

#include "cybercue/fidelity/schroeder.h"

namespace cybercue::config {

// Errors: InputError "<file>:<line>: key '<key>': <problem>".
fidelity::SchroederCriterion LoadSchroederCriterion(const std::string& file);

}  // namespace cybercue::config
