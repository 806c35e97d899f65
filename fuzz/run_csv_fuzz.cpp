// libFuzzer target: a run CSV (io::ReadRunCsv) (fuzz/fuzz_common.h states the contract).
#include "cybercue/io/run_csv.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("", ".csv", data, size, [](const std::string& path) { cybercue::io::ReadRunCsv(path); });
}
