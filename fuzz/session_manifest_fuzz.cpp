// libFuzzer target: a session manifest, DIR/<subject>/session.json, which
// resuming trusts (session::ReadManifest) (fuzz/fuzz_common.h states the contract).
#include "cybercue/session/manifest.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("sessions", ".json", data, size,
                             [](const std::string& path) { cybercue::session::ReadManifest(path); });
}
