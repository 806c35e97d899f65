#pragma once
// cybercue.cue(): the binding of cueing::Cue (cueing/cue.h). module.cpp hands
// it the argument resolvers the other functions use (common.h,
// config_objects.h: shipped names, config objects, the bundled config dir).
#include <pybind11/pybind11.h>

#include <functional>
#include <string>
#include <utility>

#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/chain.h"

namespace cybercue::python {

struct CueArgs {
  // washout= (name, path or Washout object) -> the chain and its label.
  std::function<std::pair<washout::ChainSpec, std::string>(const pybind11::object&)> washout;
  // platform= (None, path or Platform object) -> the platform and its label.
  std::function<std::pair<platform::PlatformConfig, std::string>(const pybind11::object&)> platform;
  // The config directory the defaults come from.
  std::function<std::string()> config_dir;
};

void BindCue(pybind11::module_& m, CueArgs args);

}  // namespace cybercue::python
