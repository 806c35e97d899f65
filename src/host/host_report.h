#pragma once
// The host run's timing report (private to src/host): the JSON members that
// follow rt::TimingJson's and the latency histograms of the app's report
// lines, from the writer's measurements and the run's outcome.
#include "cybercue/host/host_loop.h"
#include "host_writer.h"

namespace cybercue::host::detail {

// Fills res.timing_extra, the latency histograms and res.period_ns. Reads
// res's outcome (state, fault, counts): call after everything else is in.
void TimingReport(const Writer& writer, bool live_stick, double rate_hz, HostResult& res);

}  // namespace cybercue::host::detail
