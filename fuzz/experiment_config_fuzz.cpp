// libFuzzer target: the experiment config (io::LoadExperimentConfig) (fuzz/fuzz_common.h states the contract).
#include "cybercue/io/experiment_config.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("", ".yaml", data, size,
                             [](const std::string& path) { cybercue::io::LoadExperimentConfig(path); });
}
