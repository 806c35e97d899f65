// libFuzzer target: a tune spec (cueing::LoadTuneSpec: the platform, the chain
// and the parameter paths it names are loaded and checked too) (fuzz/fuzz_common.h
// states the contract).
#include "cybercue/cueing/tune.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("tune", ".yaml", data, size,
                             [](const std::string& path) { cybercue::cueing::LoadTuneSpec(path); });
}
