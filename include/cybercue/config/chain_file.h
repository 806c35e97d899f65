#pragma once
// Loading a washout chain file (config/washout/*.yaml; the keys are listed in
// washout/chain.h). Unknown keys are errors, and every block is built once
// with dt = 0.01 to check its parameters.
#include <string>

#include "cybercue/io/yaml_reader.h"
#include "cybercue/washout/chain.h"

namespace cybercue::config {

// A chain file with a top-level `type: <name>` other than `channels` (the
// default) is loaded by the loader registered for that name, which receives
// the whole map (and must Finish() it). The MPC area registers `mpc`
// (cybercue/mpc/mpc.h, RegisterMpcChainType); the cybercue command does that
// at start. Registration is not thread-safe: do it before loading.
using ChainTypeLoader = washout::ChainSpec (*)(io::YamlMap& map);
void RegisterChainType(const std::string& type, ChainTypeLoader loader);

// Errors: InputError "<file>:<line>: key '<path>': <problem>".
washout::ChainSpec LoadChainSpec(const std::string& file);
washout::ChainSpec ChainSpecFromYaml(io::YamlMap& map);

// The optional `pilot_reference_point: {aircraft: [x, y, z], cabin: [x, y, z]}`
// (m; the aircraft one from the c.g. in body axes, the cabin one from the
// platform origin in platform axes) of a chain file, into `spec` (a missing
// key leaves its point as it is). Every chain type reads it here.
void ReadPilotReferencePoint(io::YamlMap& map, washout::ChainSpec* spec);

}  // namespace cybercue::config
