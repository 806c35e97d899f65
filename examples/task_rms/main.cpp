// Loads the shipped task, flies one condition with the simulated pilot by
// stepping the tick, and prints the RMS tracking error over the window.
//   task_rms CONFIG_DIR CONDITION        e.g. task_rms /usr/share/cybercue/config k1-w0.5
#include <cmath>
#include <cstdio>
#include <string>

#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/roll_tracking_task.h"

int main(int argc, char** argv) {
  using namespace cybercue;
  if (argc != 3) return std::fprintf(stderr, "usage: task_rms CONFIG_DIR CONDITION\n"), 2;
  const auto cfg = config::LoadTaskConfig(std::string(argv[1]) + "/roll-tracking.yaml");
  for (const auto& c : cfg.conditions) {
    if (c.name != argv[2]) continue;
    task::RollTrackingTask task(cfg.task, c, config::LoadMotionSetup(cfg, "", ""));
    pilot::SimulatedPilot pilot(config::LoadPilotFile(config::DefaultPilotFile(cfg, c)), cfg.task.dt, 1, true);
    const long long n = cfg.task.ticks(), first = n - cfg.task.window_ticks();
    double sum = 0;
    for (long long k = 0; k < n; ++k) {
      const double e = task.observation().e;
      if (k >= first) sum += e * e;
      task.Step(pilot.Next(task.observation()));
    }
    std::printf("%s rms_e_deg %.6f\n", c.name.c_str(), std::sqrt(sum / double(n - first)) * 180.0 / M_PI);
    return 0;
  }
  return std::fprintf(stderr, "task_rms: no condition %s\n", argv[2]), 1;
}
