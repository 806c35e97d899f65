// cybercue simulate: the tracking loop closed by the simulated pilot (Fig. 4).
// Same loop (RunOffline) and same writer (WriteRunCsv) as replay, so the run
// files have one format whoever flies.
#include <cstdint>
#include <string>

#include "command.h"
#include "run_inputs.h"
#include "cybercue/error.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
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
  const ResolvedRun r = Resolve(o.run);
  const auto pilot = o.pilot.Make(r);
  task::RollTrackingTask task(r.cfg.task, r.condition, r.motion);
  WriteRun(o.out, task::RunOffline(task, *pilot, r.cfg.task.ticks()), r, o.sim_cue);
  return 0;
}

Registrar reg{"simulate", "Run the tracking loop closed by the simulated pilot model (seed Fig. 4)",
              [](CLI::App& sub) -> Action {
                auto o = std::make_shared<SimulateOptions>();
                o->run.AddOptions(sub);
                o->pilot.AddOptions(sub);
                AddSimCueFlag(sub, &o->sim_cue);
                sub.add_option("--out", o->out, "Output run CSV (t,ft,fd,phi,e,phi_w,u, then pose, legs, limited; degrees)")->required();
                return [o] { return RunSimulate(*o); };
              }};

}  // namespace
}  // namespace cybercue::app
