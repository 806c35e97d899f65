// libFuzzer target: an aircraft motion CSV for `cybercue tune`
// (cueing::ReadAircraftMotionCsv at the task's dt, 0.01 s) (fuzz/fuzz_common.h
// states the contract).
#include "cybercue/cueing/tune.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return cybercue::fuzz::Run("tune", ".csv", data, size,
                             [](const std::string& path) { cybercue::cueing::ReadAircraftMotionCsv(path, 0.01); });
}
