// libFuzzer target: a recorded stick (io::LoadStickCsv, the --stick FILE.csv of
// replay and host) at the task's 100 Hz for 50 ticks, so that the seeds' rows
// reach the rate checks (fuzz/fuzz_common.h states the contract).
#include "cybercue/io/run_csv.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr double kDt = 0.01;      // s, the task's tick
  constexpr long long kTicks = 50;  // rows the seeds hold at least
  return cybercue::fuzz::Run("", ".csv", data, size,
                             [](const std::string& path) { cybercue::io::LoadStickCsv(path, kDt, kTicks); });
}
