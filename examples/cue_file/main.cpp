// Cues an aircraft motion file (total specific force, as an accelerometer
// reads it) through a washout chain on the shipped platform, writes cue.csv
// and cue.json, and prints the peak pitch setpoint and the pitch-rate fit.
//   cue_file CONFIG_DIR MOTION.csv WASHOUT.yaml OUT_DIR
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"

int main(int argc, char** argv) {
  using namespace cybercue;
  if (argc != 5) return std::fprintf(stderr, "usage: cue_file CONFIG_DIR MOTION.csv WASHOUT.yaml OUT_DIR\n"), 2;
  const auto motion = cueing::ReadMotionCsv(argv[2]);
  cueing::CueOptions opt;
  opt.specific_force = cueing::SpecificForce::kTotal;
  const auto platform = config::LoadPlatformConfig(std::string(argv[1]) + "/platform/simona.yaml");
  const auto result = cueing::Cue(motion, config::LoadChainSpec(argv[3]), platform, opt);
  cueing::WriteCueFiles(result, argv[4]);
  double peak = 0;
  for (double v : result.table.Column("pitch")) peak = std::max(peak, std::abs(v));
  std::printf("ticks %lld peak_pitch_deg %.6f q_rms_difference %.9g limited %lld\n",
              static_cast<long long>(result.ticks), peak, result.axes[4].rms_difference,
              static_cast<long long>(result.limited_ticks));
  return 0;
}
