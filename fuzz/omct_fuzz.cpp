// libFuzzer target: an OMCT test definition (cueing::LoadOmctDefinition) (fuzz/fuzz_common.h states the contract).
#include "cybercue/cueing/omct.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("omct", ".yaml", data, size,
                             [](const std::string& path) { cybercue::cueing::LoadOmctDefinition(path); });
}
