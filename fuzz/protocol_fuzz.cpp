// libFuzzer target: a session protocol (session::LoadProtocol) (fuzz/fuzz_common.h states the contract).
#include "cybercue/session/protocol.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("protocols", ".yaml", data, size,
                             [](const std::string& path) { cybercue::session::LoadProtocol(path, {}); });
}
