#include "cybercue/rt/rt_loop.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "cybercue/error.h"

namespace cybercue::rt {
namespace {

// Touches a stack region so its pages are resident before the loop starts.
void PrefaultStack(size_t bytes) {
  if (bytes == 0) return;
  volatile unsigned char* p = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (size_t i = 0; i < bytes; i += 4096) p[i] = 0;
}

}  // namespace

std::vector<std::string> ApplyRtSettings(const RtSettings& s) {
  std::vector<std::string> warnings;
  if (s.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      warnings.push_back(std::string("mlockall failed (") + std::strerror(errno) +
                         "); pages may fault in the loop. Raise the memlock limit "
                         "(ulimit -l unlimited, or CAP_IPC_LOCK)");
    else
      PrefaultStack(s.prefault_stack_bytes);
  }
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(s.cpu, &set);
    if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc != 0)
      warnings.push_back("cannot pin the loop to CPU " + std::to_string(s.cpu) + " (" + std::strerror(rc) + ")");
  }
  if (s.fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = s.fifo_priority;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0)
      warnings.push_back("SCHED_FIFO priority " + std::to_string(s.fifo_priority) + " not permitted (" +
                         std::strerror(rc) + "); running SCHED_OTHER. Grant rtprio (limits.conf) or CAP_SYS_NICE");
  }
  return warnings;
}

std::string SetThreadFifo(unsigned long handle, int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  if (const int rc = pthread_setschedparam(static_cast<pthread_t>(handle), SCHED_FIFO, &sp); rc != 0)
    return "helper thread: SCHED_FIFO priority " + std::to_string(priority) + " not permitted (" + std::strerror(rc) +
           ")";
  return {};
}

bool IsFifo() {
  int policy = 0;
  sched_param sp{};
  pthread_getschedparam(pthread_self(), &policy, &sp);
  return policy == SCHED_FIFO;
}

RtLoop::RtLoop(double rate_hz) {
  if (!(rate_hz > 0.0) || rate_hz > 1000.0 || !std::isfinite(rate_hz))
    throw InputError("--rate " + std::to_string(rate_hz) + ": must be in (0, 1000] Hz");
  period_ns_ = std::llround(1e9 / rate_hz);
}

}  // namespace cybercue::rt
