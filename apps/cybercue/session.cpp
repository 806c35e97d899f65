// cybercue session: the experiment operator's tool (docs/session.md). Parses
// flags; session::RunSession does the work (protocol, order, runs through the
// host library, data, manifest, resume).
#include <memory>
#include <string>

#include "command.h"
#include "rt_flags.h"
#include "cybercue/session/session.h"

namespace cybercue::app {
namespace {

struct Options {
  session::SessionOptions s;
  rt::RtSettings rt;
};

Registrar session_command{
    "session",
    "Run (or resume) one subject's experiment session: training and measurement runs per condition "
    "in a Latin-square order, with the cockpit over LCM (or --pilot)",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<Options>();
      auto& s = o->s;
      sub.add_option("--protocol", s.protocol, "Protocol YAML (see config/protocols/ and docs/session.md)")->required();
      sub.add_option("--subject", s.subject, "Subject name (the folder DIR/<subject>/)")->required();
      sub.add_option("--data", s.data,
                     "Data folder: DIR/<subject>/<condition>/rep<N>.csv, as `experiment` reads with data: DIR")
          ->required();
      sub.add_option("--pilot", s.pilot,
                     "Simulated pilot file (pilot YAML or identify JSON) in place of the cockpit: a "
                     "headless dry run; each run starts by itself");
      sub.add_option("--lcm-url", s.lcm_url, std::string("LCM provider URL (default ") + session::kDefaultLcmUrl + ")");
      sub.add_option("--config", s.config, "Task file (overrides the protocol's `config`)");
      sub.add_option("--platform", s.platform, "Platform file (overrides the protocol's `platform`)");
      sub.add_flag("--no-platform", s.no_platform,
                   "No platform attached: no engage/park ramps, setpoints published as zero");
      sub.add_flag("--fast-clock", s.fast_clock,
                   "Tests and dry runs only (needs --pilot and --no-platform): runs as fast as the CPU "
                   "allows, with no countdowns, score displays or breaks");
      sub.add_flag("--allow-synthetic-stick", s.allow_synthetic_stick,
                   "Rehearsal: a human session may fly a stick that is not a cockpit's device (cybercue "
                   "stick); its runs are marked synthetic_stick in the manifest");
      AddRtFlags(sub, o->rt);
      return [o] {
        o->s.rt = &o->rt;
        session::InstallStopSignals();
        return session::RunSession(o->s);
      };
    }};

}  // namespace
}  // namespace cybercue::app
