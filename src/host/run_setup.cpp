#include "cybercue/host/run_setup.h"

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"

namespace cybercue::host {

RunSetup ResolveRun(const std::string& config, const std::string& condition, const std::string& platform,
                    const std::string& washout) {
  RunSetup r;
  r.cfg = config::LoadTaskConfig(config.empty() ? config::DefaultTaskFile() : config);
  r.condition = config::ResolveCondition(r.cfg, condition);
  r.motion = config::LoadMotionSetup(r.cfg, platform, washout);
  return r;
}

std::unique_ptr<pilot::SimulatedPilot> MakePilot(const RunSetup& s, const std::string& file, uint64_t seed,
                                                 bool remnant_on) {
  const std::string f = file.empty() ? config::DefaultPilotFile(s.cfg, s.condition) : file;
  return std::make_unique<pilot::SimulatedPilot>(config::LoadPilotFile(f), s.cfg.task.dt, seed, remnant_on);
}

}  // namespace cybercue::host
