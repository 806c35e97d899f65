// The host run's timing report (host_report.h).
#include "host_report.h"

#include <cmath>
#include <string>

namespace cybercue::host::detail {

// The specified keys come from rt::TimingJson; these follow them: every
// tick's wake -> setpoints published, and with a live stick the arrival ->
// setpoints published latency (one period + 1 ms bound), split into the
// wait for the tick and the processing after it; then the fault.
void TimingReport(const Writer& writer, bool live_stick, double rate_hz, HostResult& res) {
  const int64_t period_ns = std::llround(1e9 / rate_hz);
  std::string extra = rt::HistogramJsonMember("setpoint_publish_us", writer.wake_to_publish()) + ", " +
                      rt::HistogramJsonMember("writer_handoff_us", writer.handoff());
  if (live_stick) {
    extra += ", " + rt::HistogramJsonMember("stick_to_setpoint_us", writer.arrival_to_publish()) + ", " +
             rt::HistogramJsonMember("stick_wait_us", writer.arrival_wait()) + ", " +
             rt::HistogramJsonMember("stick_processing_us", writer.arrival_processing()) + ", " +
             "\"stick_to_setpoint_over_bound\": " + std::to_string(writer.arrival_over_bound()) + ", " +
             "\"stick_to_setpoint_bound_us\": " + std::to_string((period_ns + 1'000'000) / 1000) + ", " +
             rt::HistogramJsonMember("sender_to_setpoint_us", writer.stick_latency()) + ", " +
             "\"stick_foreign_rejected\": " + std::to_string(res.stick.foreign) + ", " +
             "\"stick_invalid\": " + std::to_string(res.stick.invalid);
  }
  extra += ", \"state\": \"" + std::string(StateName(res.final_state)) +
           "\", \"fault_code\": " + std::to_string(static_cast<int>(res.fault)) + ", \"fault\": \"" +
           FaultName(res.fault) + "\", \"fault_tick\": " + std::to_string(res.fault_tick) +
           ", \"run_ticks\": " + std::to_string(res.run_ticks) + ", \"dropped\": " + std::to_string(res.dropped) +
           ", \"writer_waits\": " + std::to_string(res.writer_waits) +
           ", \"publish_errors\": " + std::to_string(res.publish_errors) +
           ", \"dds_errors\": " + std::to_string(res.dds_errors) +
           ", \"limited_ticks\": " + std::to_string(res.limited_ticks) +
           ", \"washout_fallbacks\": " + std::to_string(res.washout_fallbacks);
  res.timing_extra = extra;
  // The latency histograms, for the app's report lines.
  res.arrival_to_publish = writer.arrival_to_publish();
  res.arrival_wait = writer.arrival_wait();
  res.arrival_processing = writer.arrival_processing();
  res.sender_to_publish = writer.stick_latency();
  res.arrival_over_bound = writer.arrival_over_bound();
  res.period_ns = period_ns;
}

}  // namespace cybercue::host::detail
