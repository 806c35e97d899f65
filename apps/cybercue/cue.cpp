// cybercue cue: any aircraft motion through the complete cueing chain
// (cueing/cue.h): washout -> limiter -> IK -> actuator model -> FK -> what the
// simulator pilot feels, and the perceived motion of both.
//   cybercue cue --motion FILE --washout W [--platform P] [--no-actuator]
//                [--hold linear|zoh] [--specific-force total|incremental]
//                [--rate HZ] [--perception FILE] [--no-figures] --out DIR
// W is a chain file, the name of a shipped chain (config/washout/<W>.yaml) or
// a motion condition name for the seed's Eq. (1). Writes DIR/cue.csv,
// DIR/cue.json and, unless --no-figures, DIR/figures/cue-*.png
// (scripts/plot_cue.py). Bad input: one line, exit 1, nothing written.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "command.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/error.h"
#include "cybercue/io/text.h"
#include "cybercue/washout/chain.h"
#include "washout_arg.h"

namespace cybercue::app {
namespace {

namespace fs = std::filesystem;

struct CueCliOptions {
  std::string motion, washout, platform, hold = "linear", specific_force, perception, out;
  double rate = 0.0;
  CLI::Option* rate_opt = nullptr;
  bool no_actuator = false, no_figures = false;
};

int RunCue(const CueCliOptions& o) {
  // Everything is read and computed before anything is written.
  cueing::CueOptions opt;
  if (!washout::ParseHold(o.hold, &opt.hold)) throw InputError("--hold: '" + o.hold + "' is not linear or zoh");
  if (!o.specific_force.empty() && !cueing::ParseSpecificForce(o.specific_force, &opt.specific_force))
    throw InputError("--specific-force: '" + o.specific_force + "' is not total or incremental");
  if (o.rate_opt && o.rate_opt->count() > 0 && !(std::isfinite(o.rate) && o.rate > 0.0))
    throw InputError("--rate: must be a finite rate > 0 (Hz)");
  opt.rate_hz = o.rate;
  opt.actuator = !o.no_actuator;
  const std::string pfile = o.platform.empty() ? config::DefaultPlatformFile() : o.platform;
  const auto pcfg = config::LoadPlatformConfig(pfile);
  std::string wlabel;
  const auto chain = ResolveWashout(o.washout, &wlabel);
  opt.perception = cueing::LoadPerceptionFile(o.perception.empty() ? cueing::DefaultPerceptionFile() : o.perception);
  opt.washout_label = wlabel;
  opt.platform_label = pfile;
  const auto motion = cueing::ReadMotionCsv(o.motion);
  const auto result = cueing::Cue(motion, chain, pcfg, opt);
  cueing::WriteCueFiles(result, o.out);

  std::printf("cue: %lld ticks at %.6g Hz (%s, hold %s, specific force %s, actuator model %s)\n",
              static_cast<long long>(result.ticks), result.rate_hz, wlabel.c_str(), washout::HoldName(result.hold),
              cueing::SpecificForceName(result.specific_force), result.actuator ? "on" : "off");
  double stroke = 0.0;
  for (double s : result.stroke_used) stroke = std::max(stroke, s);
  std::printf("cue: stroke used %.3f, limited on %lld ticks, washout limits on %lld ticks\n", stroke,
              static_cast<long long>(result.limited_ticks), static_cast<long long>(result.washout_limited_ticks));
  std::printf("cue: wrote %s and %s\n", (fs::path(o.out) / "cue.csv").c_str(), (fs::path(o.out) / "cue.json").c_str());
  if (!o.no_figures) {
    const char* py = std::getenv("CYBERCUE_PYTHON");
    const std::string python = py && *py ? py : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
    const std::string script =
        (fs::path(CYBERCUE_SOURCE_CONFIG_DIR).parent_path() / "scripts" / "plot_cue.py").string();
    const std::string cmd = io::ShellQuote(python) + " " + io::ShellQuote(script) + " " + io::ShellQuote(o.out);
    std::fflush(stdout);
    if (std::system(cmd.c_str()) != 0)
      std::fprintf(stderr, "cue: warning: plotting failed (%s); the CSV and JSON are complete\n", cmd.c_str());
  }
  return 0;
}

Registrar cue_command{
    "cue",
    "Cue an aircraft motion file through the complete chain (washout, limiter, IK, actuator model, FK): "
    "the platform's pose, legs and what the simulator pilot feels",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<CueCliOptions>();
      sub.add_option("--motion", o->motion,
                     "Motion CSV: t (s, uniform), fx fy fz (m/s^2), p q r (rad/s), optional phi theta psi "
                     "(rad)")
          ->required();
      sub.add_option("--washout", o->washout,
                     "Washout chain file, a chain of config/washout/ (classical) or a condition name for Eq. (1)")
          ->required();
      sub.add_option("--platform", o->platform, "Platform file (default: config/platform/simona.yaml)");
      sub.add_flag("--no-actuator", o->no_actuator,
                   "Drive the platform by its setpoints; by default the platform file's motion_model "
                   "parameters are used even if it is not enabled there");
      sub.add_option("--hold", o->hold, "How the inputs vary between samples: linear (default, as the host) or zoh");
      sub.add_option("--specific-force", o->specific_force,
                     "total (accelerometer: fz ~ -9.81 level) or incremental (level 1 g removed); "
                     "required unless the file says '# specific_force: ...'");
      o->rate_opt = sub.add_option("--rate", o->rate, "The chain's rate, Hz (default: the file's own rate)");
      sub.add_option("--perception", o->perception,
                     "Perception models (default: config/perception/telban-cardullo-2005.yaml)");
      sub.add_flag("--no-figures", o->no_figures, "Do not run scripts/plot_cue.py");
      sub.add_option("--out", o->out, "Output directory")->required();
      return [o] { return RunCue(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
