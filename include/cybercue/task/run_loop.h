#pragma once
// Drives the task offline, as fast as possible: at each tick the stick source
// sees the observation, its u is logged with the state and applied. This is
// the loop of simulate and replay; the host runs the same task calls on the
// real-time clock.
#include <vector>

#include "cybercue/task/recorded_stick.h"
#include "cybercue/task/roll_tracking_task.h"
#include "cybercue/task/stick_source.h"

namespace cybercue::task {

// Resets task and source, runs `ticks` ticks and returns one row per tick.
// Throws std::runtime_error if the integrator failed.
std::vector<RunRow> RunOffline(RollTrackingTask& task, StickSource& source, long long ticks);

}  // namespace cybercue::task
