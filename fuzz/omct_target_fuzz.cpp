// libFuzzer target: an OMCT target file for `cybercue tune` (cueing::LoadOmctTarget)
// (fuzz/fuzz_common.h states the contract).
#include "cybercue/cueing/tune.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("tune", ".yaml", data, size, [](const std::string& path) {
    cybercue::cueing::TuneObjective objective;
    cybercue::cueing::LoadOmctTarget(path, &objective);
  });
}
