#pragma once
// --washout W of `cue` and `host --motion`: a chain file, the name of a
// shipped chain (config/washout/<W>.yaml) or a motion condition name for the
// seed's Eq. (1).
#include <filesystem>
#include <string>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/washout/chain.h"

namespace cybercue::app {

inline washout::ChainSpec ResolveWashout(const std::string& w, std::string* label) {
  if (std::filesystem::exists(w)) {
    *label = w;
    return config::LoadChainSpec(w);
  }
  const std::string shipped = config::DefaultConfigDir() + "/washout/" + w + ".yaml";
  if (w.find('/') == std::string::npos && std::filesystem::exists(shipped)) {
    *label = shipped;
    return config::LoadChainSpec(shipped);
  }
  washout::Condition c;
  for (const auto& s : washout::SeedConditions())
    if (s.name == w) {
      *label = "Eq. (1) " + s.name;
      return washout::Eq1ChainSpec(s);
    }
  if (washout::ParseConditionName(w, &c)) {
    *label = "Eq. (1) " + c.name;
    return washout::Eq1ChainSpec(c);
  }
  throw InputError("--washout: '" + w +
                   "' is neither a file, a chain of config/washout/ nor a condition name (no-motion, k0.5-w0.5, "
                   "k1-w0.5, one-to-one, k<K>-w<omega>)");
}

}  // namespace cybercue::app
