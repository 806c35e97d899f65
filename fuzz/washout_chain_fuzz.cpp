// libFuzzer target: a washout chain file (config::LoadChainSpec) (fuzz/fuzz_common.h states the contract).
#include "cybercue/config/chain_file.h"
#include "cybercue/washout/chain.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("washout", ".yaml", data, size,
                             [](const std::string& path) { cybercue::config::LoadChainSpec(path); });
}
