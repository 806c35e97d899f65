#pragma once
// Loading a washout chain file (config/washout/*.yaml; the keys are listed in
// washout/chain.h). Unknown keys are errors, and every block is built once
// with dt = 0.01 to check its parameters.
#include <string>

#include "cybercue/io/yaml_reader.h"
#include "cybercue/washout/chain.h"

namespace cybercue::washout {

// Errors: InputError "<file>:<line>: key '<path>': <problem>".
ChainSpec LoadChainSpec(const std::string& file);
ChainSpec ChainSpecFromYaml(io::YamlMap& map);

}  // namespace cybercue::washout
