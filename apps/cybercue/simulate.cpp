// cybercue simulate: the tracking loop closed by the simulated pilot (Fig. 4).
// Same loop (RunOffline) and same writer (WriteRunCsv) as replay, so the run
// files have one format whoever flies.
#include <cstdint>
#include <string>

#include "command.h"
#include "run_inputs.h"
#include "cybercue/error.h"
#include "cybercue/config/task_config.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::app {
namespace {

struct SimulateOptions {
  RunInputs run;
  PilotInputs pilot;
  std::string out;
  bool sim_cue = false;  // --sim-cue
};

int RunSimulate(const SimulateOptions& o) {
  const host::RunSetup r = host::ResolveRun(o.run.config, o.run.condition, o.run.platform, o.run.washout);
  task::RollTrackingTask task(r.cfg.task, r.condition, r.motion);
  // An identify result of a pilot-model file (its JSON has `structure`) is
  // flown by pilot::StructuredPilot with that structure (remnant off, as for
  // any result); anything else as before.
  if (!o.pilot.file.empty() && io::YamlMap::LoadFile(o.pilot.file).Has("structure")) {
    const ident::ResultFile rf = ident::LoadResultFile(o.pilot.file);
    pilot::StructuredPilot sp(*rf.structure, rf.values, {}, r.cfg.task.dt, o.pilot.seed, false);
    WriteRun(o.out, task::RunOffline(task, sp, r.cfg.task.ticks()), r, o.sim_cue);
    return 0;
  }
  const auto pilot = o.pilot.Make(r);
  WriteRun(o.out, task::RunOffline(task, *pilot, r.cfg.task.ticks()), r, o.sim_cue);
  return 0;
}

Registrar simulate_command{
    "simulate", "Run the tracking loop closed by the simulated pilot model (seed Fig. 4)", [](CLI::App& sub) -> Action {
      auto o = std::make_shared<SimulateOptions>();
      o->run.AddOptions(sub);
      o->pilot.AddOptions(sub);
      AddSimCueFlag(sub, &o->sim_cue);
      sub.add_option("--out", o->out, "Output run CSV (t,ft,fd,phi,e,phi_w,u, then pose, legs, limited; degrees)")
          ->required();
      return [o] { return RunSimulate(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
