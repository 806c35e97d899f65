// libFuzzer target: a pilot file, YAML form (config::LoadPilotFile) (fuzz/fuzz_common.h states the contract).
#include "cybercue/config/pilot_file.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("pilots", ".yaml", data, size,
                             [](const std::string& path) { cybercue::config::LoadPilotFile(path); });
}
