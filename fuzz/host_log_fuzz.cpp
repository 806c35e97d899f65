// libFuzzer target: an LCM host log (transport::ReadHostLog) (fuzz/fuzz_common.h states the contract).
#include "cybercue/transport/host_log.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("", ".lcm", data, size,
                             [](const std::string& path) { cybercue::transport::ReadHostLog(path); });
}
