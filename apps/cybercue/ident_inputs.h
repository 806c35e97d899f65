#pragma once
// The identifier's options that `identify` and `experiment` share (model,
// measurement window start, initial state, noise model, the quality flags'
// VAF threshold), declared and parsed
// in one place so their names, help and meaning cannot drift apart.
// What depends on the experiment config (the default window start, the
// run length and the forcing's common period for the short-run rule) is
// filled in by each command from its config: `identify` from --config, the
// experiment per unit (experiment::UnitIdentifyOptions).
#include <string>

#include <CLI/CLI.hpp>

#include "cybercue/error.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/ident/structure.h"

namespace cybercue::app {

struct IdentInputs {
  std::string model;                              // --model; empty: the command's default
  double window_start = -1;                       // --window-start, s; < 0: not given
  std::string initial_state = "auto";             // --initial-state
  int noise_ar = 1;                               // --noise-ar
  double min_vaf = ident::kDefaultMinVafPercent;  // --min-vaf, %

  // experiment: the model is chosen per condition, so --model only narrows it.
  void AddOptions(CLI::App& sub, bool experiment) {
    sub.add_option("--model", model,
                   experiment ? "visual: the visual model (K_m = 0) in every condition; multimodal (default): "
                                "the multimodal model where the condition has motion, the visual one without "
                                "(the motion channel is not identifiable when phi_w = 0); or a pilot-model file "
                                "(config/models/*.yaml), its motion channel dropped where the condition has none"
                              : "multimodal (7 parameters) or visual (K_m = 0, 5 parameters), or a pilot-model "
                                "file (config/models/*.yaml; its motion channel is dropped, with a note, when "
                                "phi_w is zero throughout); default: multimodal unless phi_w is zero throughout");
    sub.add_option("--window-start", window_start,
                   "Start of the measurement window, s (default: the config's duration - window, 8.08 = 90 - "
                   "81.92). Given explicitly, runs shorter than the config's run are accepted if the window "
                   "spans the forcing's common period (81.92 s)");
    sub.add_option("--initial-state", initial_state,
                   "auto (default): rest when the record starts at rest at t = 0 (phi, and phi_w with "
                   "motion, at most 0.02 of their RMS at the first sample), else estimate; rest: the model "
                   "starts from rest at the first sample; estimate: the canals' slow state is estimated and "
                   "the fast modes get 3 s to settle (discarded from the window when the record has less "
                   "before it)")
        ->capture_default_str();
    sub.add_option("--noise-ar", noise_ar,
                   "Noise model order: 0 = white (plain output error), p = AR(p) prewhitened ML (default 1)");
    sub.add_option("--min-vaf", min_vaf,
                   "Total VAF, %, below which the result is flagged low_vaf in its quality flags (default 50, "
                   "the one threshold of identify's flags and the experiment report's)");
  }

  // The options' part of ident::Options; window_start is set only when given
  // (window_start_explicit), else left to the command. A bad value is an
  // InputError naming the option (one line, as every cybercue error).
  ident::Options Apply(ident::Options o) const {
    // A built-in name selects the seed's model as before; anything else is
    // a pilot-model file (ident::ResolveModel: InputError naming --model or
    // the file's line and key).
    if (!model.empty() && model != "multimodal" && model != "visual") {
      o.structure = ident::ResolveModel(model);
      o.model = ident::ModelKind::kAuto;
    } else {
      o.model = model.empty() ? ident::ModelKind::kAuto : ident::ParseModelKind(model);
    }
    if (window_start != -1 && !(window_start >= 0)) throw InputError("--window-start: expected a time >= 0 s");
    if (initial_state != "auto" && initial_state != "rest" && initial_state != "estimate")
      throw InputError("--initial-state: expected auto, rest or estimate, got '" + initial_state + "'");
    o.window_start_explicit = window_start >= 0;
    if (o.window_start_explicit) o.window_start = window_start;
    o.initial_state = initial_state == "rest"       ? ident::InitialState::kRest
                      : initial_state == "estimate" ? ident::InitialState::kEstimate
                                                    : ident::InitialState::kAuto;
    if (noise_ar < 0 || noise_ar > 10) throw InputError("--noise-ar: expected 0..10");
    o.noise_ar_order = noise_ar;
    if (!(min_vaf >= 0.0 && min_vaf <= 100.0)) throw InputError("--min-vaf: expected 0..100 (%)");
    o.min_vaf = min_vaf;
    return o;
  }
};

}  // namespace cybercue::app
