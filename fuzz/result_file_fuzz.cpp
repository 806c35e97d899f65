// libFuzzer target: an identifier result JSON read by ident::LoadResultFile
// (frf, the experiment's cache), the second reader of the identifier_json
// target's files (fuzz/fuzz_common.h states the contract).
#include "cybercue/ident/result_io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("pilots", ".json", data, size,
                             [](const std::string& path) { cybercue::ident::LoadResultFile(path); });
}
