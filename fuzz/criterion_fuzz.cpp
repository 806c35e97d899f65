// libFuzzer target: the criterion's region polygons (config::LoadSchroederCriterion) (fuzz/fuzz_common.h states the contract).
#include "cybercue/config/criterion_file.h"
#include "cybercue/fidelity/schroeder.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("criteria", ".yaml", data, size,
                             [](const std::string& path) { cybercue::config::LoadSchroederCriterion(path); });
}
