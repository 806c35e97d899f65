// cybercue rt-probe: a bare clock_nanosleep loop with the host's scheduling
// settings, like cyclictest, so a lab can check a machine before an experiment.
#include <cstdio>
#include <memory>
#include <string>

#include "command.h"
#include "cybercue/io/csv.h"
#include "cybercue/error.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/timing_stats.h"
#include "rt_flags.h"

namespace cybercue::app {
namespace {

struct ProbeOptions {
  double rate = 100.0;
  double duration = 10.0;
  std::string timing_out;
  rt::RtSettings rt;
};

int RunProbe(const ProbeOptions& o) {
  rt::RtLoop loop(o.rate);
  if (!(o.duration > 0.0)) throw InputError("--duration " + std::to_string(o.duration) + ": must be > 0 s");
  const auto ticks = static_cast<int64_t>(o.duration * o.rate + 0.5);
  if (!o.timing_out.empty()) io::AtomicFile probe(o.timing_out);  // fail before measuring, not after
  ApplyRtSettingsOrWarn(o.rt, "rt-probe");
  loop.Run([](const rt::TickInfo&) noexcept { return true; }, ticks);
  const auto s = loop.stats().Summary();
  std::fprintf(stderr, "cybercue rt-probe: %.0f Hz%s: %s\n", o.rate, rt::IsFifo() ? " SCHED_FIFO" : " SCHED_OTHER",
               rt::TimingLine(s).c_str());
  if (!o.timing_out.empty()) rt::WriteTimingJson(o.timing_out, s);
  std::fputs(rt::TimingJson(s).c_str(), stdout);
  return 0;
}

Registrar rt_probe_command{"rt-probe",
                           "Measure this machine's wake latency with a bare real-time loop (like cyclictest)",
                           [](CLI::App& sub) -> Action {
                             auto o = std::make_shared<ProbeOptions>();
                             sub.add_option("--rate", o->rate, "Loop rate, Hz, up to 1000 (default 100)");
                             sub.add_option("--duration", o->duration, "Seconds to run (default 10)");
                             sub.add_option("--timing-out", o->timing_out, "Write the timing JSON here too");
                             AddRtFlags(sub, o->rt);
                             return [o] { return RunProbe(*o); };
                           }};

}  // namespace
}  // namespace cybercue::app
