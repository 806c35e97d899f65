// cybercue replay: the tracking loop driven by a recorded stick.
#include <cstdio>
#include <string>
#include <vector>

#include "command.h"
#include "run_inputs.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::app {
namespace {

struct ReplayOptions {
  RunInputs run;
  std::string stick;
  std::string out;
  bool sim_cue = false;  // --sim-cue
};

int RunReplay(const ReplayOptions& o) {
  const host::RunSetup r = host::ResolveRun(o.run.config, o.run.condition, o.run.platform, o.run.washout);
  const long long n = r.cfg.task.ticks();
  const auto u = io::LoadStickCsv(o.stick, r.cfg.task.dt, n);
  task::RollTrackingTask task(r.cfg.task, r.condition, r.motion);
  task::RecordedStick stick(u);
  WriteRun(o.out, task::RunOffline(task, stick, n), r, o.sim_cue);
  return 0;
}

Registrar replay_command{
    "replay", "Run the tracking loop driven by a recorded stick (CSV with columns t,u)", [](CLI::App& sub) -> Action {
      auto o = std::make_shared<ReplayOptions>();
      o->run.AddOptions(sub);
      sub.add_option("--stick", o->stick, "Recorded stick CSV, columns t,u, one row per tick")->required();
      AddSimCueFlag(sub, &o->sim_cue);
      sub.add_option("--out", o->out, "Output run CSV")->required();
      return [o] { return RunReplay(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
