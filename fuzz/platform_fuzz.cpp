// libFuzzer target: a platform file (config::LoadPlatformConfig) (fuzz/fuzz_common.h states the contract).
#include "cybercue/config/platform_file.h"
#include "cybercue/platform/platform_config.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("platform", ".yaml", data, size,
                             [](const std::string& path) { cybercue::config::LoadPlatformConfig(path); });
}
