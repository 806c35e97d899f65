#pragma once
// What one run flies, loaded and validated before the first tick: the
// task file, the motion condition, the platform and washout. Shared by
// simulate, replay, host and session, so they resolve names and files the same
// way and fly the same pilot bit for bit.
#include <cstdint>
#include <memory>
#include <string>

#include "cybercue/config/task_config.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/roll_tracking_task.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::host {

struct RunSetup {
  config::TaskConfig cfg;
  washout::Condition condition;
  task::MotionSetup motion;
};

// config: the task file ("" = the shipped config/roll-tracking.yaml);
// condition: a name of the config or k<K>-w<omega>; platform, washout: files
// ("" = the config's platform and the condition's Eq. (1) chain). Throws
// InputError naming the file and key.
RunSetup ResolveRun(const std::string& config, const std::string& condition, const std::string& platform = {},
                    const std::string& washout = {});

// The simulated pilot of `file` (a pilot YAML or an identify result JSON; ""
// = the config's pilot for the condition), with remnant seed `seed`.
std::unique_ptr<pilot::SimulatedPilot> MakePilot(const RunSetup& s, const std::string& file, uint64_t seed,
                                                 bool remnant_on);

}  // namespace cybercue::host
