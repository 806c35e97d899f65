// libFuzzer target: an experiment plan (experiment::LoadPlan), checked against
// the shipped experiment config's conditions (fuzz/fuzz_common.h states the contract).
#include "cybercue/experiment/plan.h"
#include "cybercue/config/task_config.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const cybercue::config::TaskConfig cfg =
      cybercue::config::LoadTaskConfig(cybercue::fuzz::ConfigCopy() + "/roll-tracking.yaml");
  return cybercue::fuzz::Run("experiments", ".yaml", data, size,
                             [](const std::string& path) { cybercue::experiment::LoadPlan(path, cfg); });
}
