#pragma once
// Loading a platform file (config/platform/*.yaml): the Stewart geometry
// keys of platform/stewart.h and the optional limiter, engage and
// motion_model sections of platform/platform_config.h. Unknown keys are
// errors; every value is range-checked here and the whole config once more
// by platform::ValidatePlatformConfig.
#include <string>

#include "cybercue/io/yaml_reader.h"
#include "cybercue/platform/platform_config.h"

namespace cybercue::config {

// Errors: InputError "<file>:<line>: key '<key>': <problem>", including every
// geometry problem of GeometryProblem().
platform::PlatformConfig LoadPlatformConfig(const std::string& file);
platform::PlatformConfig PlatformConfigFromYaml(io::YamlMap& map);

// The shipped SIMONA-class geometry, config/platform/simona.yaml.
std::string DefaultPlatformFile();

}  // namespace cybercue::config
