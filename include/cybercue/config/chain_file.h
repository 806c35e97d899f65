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

}  // namespace cybercue::config
