// libFuzzer target: a stick profile (stick::LoadStickProfile) (fuzz/fuzz_common.h states the contract).
#include "cybercue/stick/stick_profile.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("sticks", ".yaml", data, size,
                             [](const std::string& path) { cybercue::stick::LoadStickProfile(path); });
}
