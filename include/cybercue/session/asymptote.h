#pragma once
// When a condition's training ends. The asymptote rule over the last L
// training scores s (RMS e, any unit):
//     (max(s) - min(s)) / mean(s) * 100 < change_pct
// i.e. the spread of the last L scores is under change_pct percent of their
// mean. Training ends after max_runs runs, or earlier after at least
// min_runs runs once the rule holds (it needs L scores).
#include <vector>

#include "cybercue/session/protocol.h"

namespace cybercue::session {

// The rule over the last `last` scores; false with fewer scores, or when their
// mean is not positive (a spread relative to zero is undefined).
bool AsymptoteReached(const std::vector<double>& scores, int last, double change_pct);

// The spread of the last `last` scores in percent of their mean (NaN when
// undefined): the number the rule compares, for the operator's console.
double SpreadPct(const std::vector<double>& scores, int last);

// True when no further training run is needed after `scores` (completed
// training runs of this condition, in order).
bool TrainingDone(const std::vector<double>& scores, const TrainingRule& r);

}  // namespace cybercue::session
