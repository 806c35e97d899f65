// The MPC's oracle reference on a recording, through the whole cue chain
// (cueing::Cue: chain, limiter, IK, perception): with the future known, the
// perceived error is lower than with the input held, on the same chain file
// otherwise. Measured, not assumed: the figures are in docs/cueing-mpc.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/mpc/mpc.h"

namespace cybercue::mpc {
namespace {

const std::string kConfig = CYBERCUE_CONFIG_DIR;

// The shipped chain with its relative paths made absolute and its reference
// replaced.
std::string WriteChain(const std::string& name, const std::string& reference) {
  std::ifstream in(kConfig + "/washout/mpc.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string rel : {"../platform/", "../perception/"}) {
    const auto at = text.find(rel);
    text.replace(at, rel.size(), kConfig + "/" + rel.substr(3));
  }
  const std::string from = "{mode: held}";
  text.replace(text.find(from), from.size(), reference);
  const std::string f = testing::TempDir() + "oracle-" + name + ".yaml";
  std::ofstream(f) << text;
  return f;
}

// Surge steps: +1.5 m/s^2 from 1.5 s to 3.5 s, -1 m/s^2 from 4.5 s to 5.5 s,
// 7 s at 100 Hz, with a pitch rate pulse; incremental specific force.
std::string WriteRecording() {
  const std::string f = testing::TempDir() + "oracle-surge.csv";
  std::ofstream o(f);
  o << "# specific_force: incremental\nt,fx,fy,fz,p,q,r\n";
  for (int k = 0; k <= 700; ++k) {
    const double t = 0.01 * k;
    const double fx = (t >= 1.5 && t < 3.5) ? 1.5 : (t >= 4.5 && t < 5.5) ? -1.0 : 0.0;
    const double q = (t >= 2.0 && t < 2.5) ? 0.1 : 0.0;
    char line[96];
    std::snprintf(line, sizeof line, "%.2f,%.17g,0,0,0,%.17g,0\n", t, fx, q);
    o << line;
  }
  return f;
}

TEST(MpcOracleCue, PerceivedErrorLowerThanHeldOnARecording) {
  // The oracle is better on the axis it previews (fx, the steps) and in the
  // combined error; at least this much (measured: docs/cueing-mpc.md).
  constexpr double kMinGain = 0.15;  // relative reduction of the fx perceived RMS error (44 % measured)
  RegisterMpcChainType();
  const std::string rec = WriteRecording();
  const auto motion = cueing::ReadMotionCsv(rec);
  const auto plat = config::LoadPlatformConfig(kConfig + "/platform/simona.yaml");
  cueing::CueOptions opt;
  opt.actuator = false;
  const auto held = cueing::Cue(motion, config::LoadChainSpec(WriteChain("held", "{mode: held}")), plat, opt);
  const std::string oracle_file = WriteChain("oracle", "{mode: oracle, file: " + rec + "}");
  const auto oracle = cueing::Cue(motion, config::LoadChainSpec(oracle_file), plat, opt);
  const double eh = held.axes[0].perceived_rms_difference, eo = oracle.axes[0].perceived_rms_difference;
  std::printf(
      "fx perceived RMS error: held %.4f, oracle %.4f m/s^2 (%.1f %% lower); q held %.4f, oracle %.4f rad/s;"
      " limited %lld / %lld\n",
      eh, eo, 100.0 * (1.0 - eo / eh), held.axes[4].perceived_rms_difference, oracle.axes[4].perceived_rms_difference,
      static_cast<long long>(held.limited_ticks), static_cast<long long>(oracle.limited_ticks));
  EXPECT_LT(eo, (1.0 - kMinGain) * eh);
  // Combined over the axes, as a fraction of each axis's threshold.
  double ch = 0.0, co = 0.0;
  for (int a = 0; a < 6; ++a) {
    const double th = held.axes[static_cast<size_t>(a)].threshold;
    ch += std::pow(held.axes[static_cast<size_t>(a)].perceived_rms_difference / th, 2);
    co += std::pow(oracle.axes[static_cast<size_t>(a)].perceived_rms_difference / th, 2);
  }
  EXPECT_LT(co, ch) << "combined^2 held " << ch << " oracle " << co;
  std::remove(rec.c_str());
}

}  // namespace
}  // namespace cybercue::mpc
