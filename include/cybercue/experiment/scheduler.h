#pragma once
// The experiment's scheduler: a pool of worker threads over independent
// tasks (the units). Each task runs on one thread; tasks are taken in index
// order; results go wherever the task writes them (index-addressed, so the
// outcome does not depend on the number of threads or the order they finish).
#include <cstddef>
#include <functional>

namespace cybercue::experiment {

// Worker threads for n tasks: jobs (0: all cores), at least 1, at most n.
int ResolveJobs(int jobs, size_t n);

// Runs task(i) for every i in [0, n) on ResolveJobs(jobs, n) threads and
// waits for all. After a task throws, no further task starts; the first
// exception is rethrown once every thread has stopped.
void RunParallel(size_t n, int jobs, const std::function<void(size_t)>& task);

}  // namespace cybercue::experiment
