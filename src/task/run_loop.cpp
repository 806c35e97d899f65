#include "cybercue/task/run_loop.h"

#include <stdexcept>

namespace cybercue::task {

std::vector<RunRow> RunOffline(RollTrackingTask& task, StickSource& source, long long ticks) {
  task.Reset();
  source.Reset();
  std::vector<RunRow> rows;
  rows.reserve(static_cast<size_t>(ticks));
  for (long long k = 0; k < ticks; ++k) {
    const double u = source.Next(task.observation());
    rows.push_back(task.Row(u));
    task.Step(u);
  }
  if (task.failed()) throw std::runtime_error("aircraft integrator failed during the run; check the aircraft model");
  return rows;
}

}  // namespace cybercue::task
