#pragma once
// Loading a pilot file (config/pilots/*.yaml) or an identifier result.
#include <string>

#include "cybercue/io/yaml_reader.h"
#include "cybercue/pilot/pilot_model.h"

namespace cybercue::config {

// Loads a pilot. Two forms:
//  * YAML with exactly the top-level keys
//      K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm, remnant: {K_n, T_n}
//    (seconds, rad/s; K_n in rad/sqrt(Hz), i.e. rad s^0.5, see pilot/simulated_pilot.h);
//  * an identifier result (JSON, which is YAML): a top-level map `parameters`
//    with exactly K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm; other
//    top-level keys are ignored and the remnant is off (K_n = 0).
// Every value must be finite and in its range (listed next to each field in
// the .cpp). Throws InputError "<file>:<line>: key '<key>': <problem>".
pilot::PilotParams LoadPilotFile(const std::string& path);
// The same from text (tests); `label` names the source in errors.
pilot::PilotParams ParsePilotText(const std::string& text, const std::string& label);
// The same from a map inside another file (e.g. an experiment plan's
// subjects.<S>.<condition>); errors name that file, line and key path.
pilot::PilotParams ParsePilotMap(const io::YamlMap& map);
// A pilot's `remnant: {K_n, T_n}` map (exactly those keys, in the ranges
// above), e.g. beside a pilot-model file's parameters in an experiment plan.
pilot::RemnantParams ReadRemnant(io::YamlMap map);

}  // namespace cybercue::config
