#include "cybercue/rt/timing_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cybercue/io/csv.h"

namespace cybercue::rt {

// Buckets: [0,1000) us by 1 us; [1,10) ms by 10 us; [10,100) ms by 100 us;
// [0.1,10) s by 1 ms; everything above in the last bucket.
int Histogram::BucketOf(int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  const int64_t us = ns / 1000;
  if (us < 1000) return static_cast<int>(us);
  if (us < 10000) return 1000 + static_cast<int>((us - 1000) / 10);
  if (us < 100000) return 1900 + static_cast<int>((us - 10000) / 100);
  const int64_t b = 2800 + (us - 100000) / 1000;
  return static_cast<int>(std::min<int64_t>(b, kBuckets - 1));
}

double Histogram::UpperEdgeUs(int b) noexcept {
  if (b < 1000) return b + 1.0;
  if (b < 1900) return 1000.0 + (b - 1000 + 1) * 10.0;
  if (b < 2800) return 10000.0 + (b - 1900 + 1) * 100.0;
  return 100000.0 + (b - 2800 + 1) * 1000.0;
}

void Histogram::Record(int64_t ns) noexcept {
  ++buckets_[static_cast<size_t>(BucketOf(ns))];
  ++count_;
  if (ns > max_ns_) max_ns_ = ns;
}

void Histogram::Clear() noexcept {
  buckets_.fill(0);
  count_ = 0;
  max_ns_ = 0;
}

double Histogram::PercentileUs(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<int64_t>(std::ceil(q * static_cast<double>(count_)));
  const int64_t want = std::clamp<int64_t>(rank, 1, count_);
  int64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[static_cast<size_t>(b)];
    if (seen >= want) return std::min(UpperEdgeUs(b), max_us());
  }
  return max_us();
}

void TimingStats::Record(int64_t wake_latency_ns, int64_t step_ns, bool overrun, int64_t skipped) noexcept {
  wake_.Record(wake_latency_ns);
  step_.Record(step_ns);
  ++ticks_;
  if (overrun) ++overruns_;
  skipped_ += skipped;
}

TimingSummary TimingStats::Summary() const noexcept {
  TimingSummary s;
  s.ticks = ticks_;
  s.overruns = overruns_;
  s.skipped_deadlines = skipped_;
  s.wake_p50_us = wake_.PercentileUs(0.50);
  s.wake_p99_us = wake_.PercentileUs(0.99);
  s.wake_max_us = wake_.max_us();
  s.step_p50_us = step_.PercentileUs(0.50);
  s.step_p99_us = step_.PercentileUs(0.99);
  s.step_max_us = step_.max_us();
  return s;
}

std::string TimingJson(const TimingSummary& s, const std::string& extra) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"ticks\": %lld, \"overruns\": %lld, "
                "\"wake_latency_us\": {\"p50\": %.3f, \"p99\": %.3f, \"max\": %.3f}, "
                "\"step_time_us\": {\"p50\": %.3f, \"p99\": %.3f, \"max\": %.3f}",
                static_cast<long long>(s.ticks), static_cast<long long>(s.overruns), s.wake_p50_us, s.wake_p99_us,
                s.wake_max_us, s.step_p50_us, s.step_p99_us, s.step_max_us);
  std::string j = buf;
  if (!extra.empty()) j += ", " + extra;
  j += "}\n";
  return j;
}

std::string HistogramJsonMember(const std::string& name, const Histogram& h) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "\"%s\": {\"p50\": %.3f, \"p99\": %.3f, \"max\": %.3f, \"count\": %lld}", name.c_str(),
                h.PercentileUs(0.5), h.PercentileUs(0.99), h.max_us(), static_cast<long long>(h.count()));
  return buf;
}

void WriteTimingJson(const std::string& path, const TimingSummary& s, const std::string& extra) {
  io::AtomicFile f(path);
  const std::string j = TimingJson(s, extra);
  if (std::fputs(j.c_str(), f.get()) < 0) throw InputError(path + ": cannot write timing JSON");
  f.Commit();
}

std::string TimingLine(const TimingSummary& s) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "ticks %lld, overruns %lld (skipped deadlines %lld); wake latency us p50 %.1f "
                "p99 %.1f max %.1f; step time us p50 %.1f p99 %.1f max %.1f",
                static_cast<long long>(s.ticks), static_cast<long long>(s.overruns),
                static_cast<long long>(s.skipped_deadlines), s.wake_p50_us, s.wake_p99_us, s.wake_max_us, s.step_p50_us,
                s.step_p99_us, s.step_max_us);
  return buf;
}

}  // namespace cybercue::rt
