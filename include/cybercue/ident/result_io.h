#pragma once
// The identifier's result as text and files: the JSON of `cybercue identify
// --out` (docs/identification.md), the human-readable table,
// the atomic writer, and the one strict reader of result files
// (`cybercue frf --pilot` and anything else that reads a result back).
#include <optional>
#include <string>

#include "cybercue/config/pilot_file.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/pilot/pilot_model.h"

namespace cybercue::ident {

// JSON text of the result (docs/identification.md), and a human-readable table.
std::string ToJson(const Result& r);
std::string FormatTable(const Result& r);

// Writes ToJson(r) atomically (no partial file on failure).
void WriteResultJson(const std::string& path, const Result& r);

// A result file read back: the top-level `model` ("multimodal" | "visual")
// and `parameters` (exactly K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm,
// each finite and in the pilot file's range: parsed by config::ParsePilotMap,
// the same code as config::LoadPilotFile's result form, so the two cannot
// disagree). The remnant is off (K_n = 0). `quality`, when present, is read
// strictly: exactly flagged, at_bound, near_bound, nonfinite_se, low_vaf,
// min_vaf (lists of parameter names, min_vaf in [0, 100] %), `flagged`
// consistent with the flags; results written before it existed have none.
// Other top-level keys are the result's own outputs (std_errors, vaf, ...)
// and are not read.
// Throws InputError "<file>:<line>: key '<key>': <problem>".
// A result of a pilot-model structure (its JSON has `structure`: channels,
// blocks, parameter names and bounds) is read into `structure` and `values`
// (the structure's order; `parameters` must hold exactly its names, finite);
// `params` then holds the seed's parameters by role (SeedFromValues) and
// `model` is multimodal when it has a motion channel; its `quality` is read
// as above, the flags naming the structure's own parameters (e.g. T_I).
struct ResultFile {
  ModelKind model = ModelKind::kMultimodal;
  pilot::PilotParams params;
  std::optional<Quality> quality;
  std::optional<pilot::ModelStructure> structure;
  std::vector<double> values;
};
ResultFile LoadResultFile(const std::string& path);
// The same from text (tests); `label` names the source in errors.
ResultFile ParseResultText(const std::string& text, const std::string& label);

}  // namespace cybercue::ident
