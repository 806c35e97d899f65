#pragma once
// Quality flags of one identification: what makes an estimate suspect even
// though the optimiser returned normally. Computed by Identify() (identifier.h)
// and written into the result's JSON under "quality" (result_io.h):
//   at_bound      free parameters within 1e-6 of their range from a bound
//                 (the same list as Result::at_bound);
//   near_bound    free parameters not at a bound but within one first polish
//                 step of it: BOBYQA moves a start closer to a bound than its
//                 initial step out to bound + step, so an estimate still there
//                 is one the polish never improved (a stuck estimate);
//   nonfinite_se  free parameters whose standard error is NaN or Inf;
//   low_vaf       the total VAF over the window (unclipped, %) below min_vaf.
// The VAF threshold is the one setting shared with the experiment report's
// flags (kDefaultMinVafPercent).
// Offline only (allocates).
#include <array>
#include <string>
#include <vector>

#include "cybercue/ident/param_layout.h"

namespace cybercue::ident {

inline constexpr double kDefaultMinVafPercent = 50.0;  // %, the one setting shared with the report

struct Quality {
  std::vector<std::string> at_bound, near_bound, nonfinite_se;  // parameter names (kParamNames)
  bool low_vaf = false;
  double min_vaf = kDefaultMinVafPercent;  // %, threshold of low_vaf
  // Any flag set.
  bool flagged() const;
  // One plain sentence per flag, e.g. "K_v at a bound", "T_L within one first
  // polish step of a bound", "standard error of tau_m not finite", "total
  // VAF below 50 %"; empty when not flagged.
  std::vector<std::string> Reasons() const;
};

// The inputs of the flags, in the canonical parameter order (ParamIndex).
struct QualityInputs {
  ParamLayout layout{true};                   // which parameters are free
  std::array<double, kNumParams> value{};     // estimates
  std::array<double, kNumParams> lo{}, hi{};  // bounds
  // Width of the near-bound band per parameter: the largest first step of
  // the polishes of the full parameter vector (0: no band).
  std::array<double, kNumParams> first_step{};
  std::array<double, kNumParams> std_error{};  // NaN/Inf: not finite
  double vaf_total_unclipped = 0.0;            // %
  double min_vaf = kDefaultMinVafPercent;      // %
};
inline constexpr double kAtBoundTolRel = 1e-6;  // at a bound: within 1e-6 of the range

Quality AssessQuality(const QualityInputs& in);

}  // namespace cybercue::ident
