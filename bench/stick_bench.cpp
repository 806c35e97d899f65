// Stick event -> publish latency on this machine, with an SDL2 virtual
// joystick in place of the USB device (target: <= 1 ms at p99).
//
// An injector moves the virtual axis to a new random value at random times
// (1-5 ms apart, so not locked to the poll grid) and waits for the reader to
// publish it. Two figures:
//   reader:     the StickReader's own histogram, the poll that saw the value
//               -> the callback returned ("stick_event_to_publish_us" in the
//               cockpit's timing JSON);
//   end-to-end: SDL_JoystickSetVirtualAxis called -> the callback published,
//               i.e. plus the wait for the next poll (up to one poll period):
//               what a real device adds when its event lands between polls.
// The callback publishes on LCM (LcmBus::Publish), as the cockpit's does, so
// the UDP send is inside both figures.
//
//   build/bin/stick_bench [--events N] [--poll-us P] [--lcm-url URL] [--fifo PRIO]
// then the Google Benchmark micro-benchmarks (MapAxis, one poll).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <SDL.h>

#include "cybercue/error.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/timing_stats.h"
#include "cybercue/stick/stick_reader.h"
#include "cybercue/transport/lcm_bus.h"

namespace {
using namespace cybercue;

stick::StickProfile BenchProfile() {
  stick::StickProfile p;
  p.device = "stick bench";
  p.axis = 0;
  p.gain_deg = 10.0;
  return p;
}

int AttachVirtual() {
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
  d.naxes = 2;
  d.nbuttons = 2;
  d.name = "stick bench";
  return SDL_JoystickAttachVirtualEx(&d);
}

struct Args {
  int events = 5000;
  int poll_us = 500;
  int fifo = 0;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
};

void PrintHist(const char* what, const rt::Histogram& h) {
  std::printf("  %-46s p50 %7.1f us   p99 %7.1f us   max %8.1f us   (n = %lld)\n", what, h.PercentileUs(0.5),
              h.PercentileUs(0.99), h.max_us(), static_cast<long long>(h.count()));
}

int MeasureLatency(const Args& a) {
  const int index = AttachVirtual();
  if (index < 0) {
    std::fprintf(stderr, "stick_bench: cannot attach a virtual joystick: %s\n", SDL_GetError());
    return 1;
  }
  SDL_Joystick* j = SDL_JoystickOpen(index);
  transport::LcmBus bus(a.lcm_url);
  const stick::StickProfile profile = BenchProfile();

  // The injector's pending event: the u it expects; the callback stamps when
  // it published it.
  std::atomic<double> pending_u{std::nan("")};
  std::atomic<bool> matched{true};
  std::atomic<int64_t> matched_at{0};
  rt::Histogram e2e;
  std::atomic<int64_t> publish_errors{0};
  auto publish = [&](const transport::StickMsg& m) {
    if (bus.Publish(m) != 0) publish_errors.fetch_add(1, std::memory_order_relaxed);
    if (!matched.load(std::memory_order_acquire) && m.u == pending_u.load(std::memory_order_relaxed)) {
      matched_at.store(rt::MonotonicNs(), std::memory_order_relaxed);
      matched.store(true, std::memory_order_release);
    }
  };
  stick::StickReaderOptions opt;
  opt.poll_period_ns = static_cast<int64_t>(a.poll_us) * 1000;
  opt.fifo_priority = a.fifo;
  stick::StickReader reader(profile, publish, opt);
  for (const std::string& w : reader.Start()) std::fprintf(stderr, "%s\n", w.c_str());

  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> raw_dist(-32000, 32000);
  std::uniform_int_distribution<int64_t> gap_dist(1'000'000, 5'000'000);
  int prev = 0, lost = 0, untimed = 0;
  int64_t next = rt::MonotonicNs() + 20'000'000;
  for (int i = 0; i < a.events; ++i) {
    rt::RtLoop::SleepUntil(next);
    int raw;
    do raw = raw_dist(rng);
    while (raw == prev || stick::MapAxis(profile, raw) == stick::MapAxis(profile, prev));
    prev = raw;
    pending_u.store(stick::MapAxis(profile, raw), std::memory_order_relaxed);
    matched.store(false, std::memory_order_release);
    // The event happens somewhere inside [before, after]; a sample whose
    // bracket is wider than 20 us (the injector was preempted) is not timed.
    const int64_t before = rt::MonotonicNs();
    SDL_JoystickSetVirtualAxis(j, 0, static_cast<Sint16>(raw));
    const int64_t after = rt::MonotonicNs();
    const int64_t guard = after + 1'000'000'000;
    while (!matched.load(std::memory_order_acquire) && rt::MonotonicNs() < guard)
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    if (!matched.load(std::memory_order_acquire)) {
      ++lost;
      matched = true;
    } else if (after - before <= 20'000) {
      e2e.Record(matched_at.load(std::memory_order_relaxed) - before);
    } else {
      ++untimed;
    }
    next = rt::MonotonicNs() + gap_dist(rng);
  }
  reader.Stop();
  const stick::StickStatus st = reader.status();
  std::printf("stick event -> publish, %d events, poll period %d us, LCM %s%s\n", a.events, a.poll_us,
              a.lcm_url.c_str(), a.fifo > 0 ? ", SCHED_FIFO" : "");
  PrintHist("reader (poll saw it -> callback returned):", reader.event_to_publish());
  PrintHist("end-to-end (axis set -> published):", e2e);
  std::printf(
      "  polls %lld, skipped deadlines %lld, messages %lld, publish errors %lld, events never seen %d,"
      " not timed (injector preempted) %d\n",
      static_cast<long long>(st.polls), static_cast<long long>(st.skipped_deadlines),
      static_cast<long long>(st.published), static_cast<long long>(publish_errors.load()), lost, untimed);
  std::printf("  timing JSON member: %s\n\n", reader.TimingJsonMember().c_str());
  SDL_JoystickClose(j);
  SDL_JoystickDetachVirtual(index);
  return lost == 0 ? 0 : 2;
}

// --- micro-benchmarks ---------------------------------------------------

void BM_MapAxis(benchmark::State& s) {
  stick::StickProfile p = BenchProfile();
  p.deadband = 0.05;
  p.centre = 120;
  p.min = -31000;
  p.max = 30000;
  int raw = -32768;
  for (auto _ : s) {
    benchmark::DoNotOptimize(stick::MapAxis(p, raw));
    raw = raw == 32767 ? -32768 : raw + 1;
  }
}
BENCHMARK(BM_MapAxis);

// What one poll costs SDL: update the joysticks, read one axis.
void BM_SdlPoll(benchmark::State& s) {
  const int index = AttachVirtual();
  SDL_Joystick* j = SDL_JoystickOpen(index);
  int v = 0;
  for (auto _ : s) {
    SDL_JoystickSetVirtualAxis(j, 0, static_cast<Sint16>(v++ & 0x3fff));
    SDL_JoystickUpdate();
    benchmark::DoNotOptimize(SDL_JoystickGetAxis(j, 0));
  }
  SDL_JoystickClose(j);
  SDL_JoystickDetachVirtual(index);
}
BENCHMARK(BM_SdlPoll);

}  // namespace

int main(int argc, char** argv) {
  Args a;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool has_value = i + 1 < argc;
    if (k == "--events" && has_value)
      a.events = std::atoi(argv[++i]);
    else if (k == "--poll-us" && has_value)
      a.poll_us = std::atoi(argv[++i]);
    else if (k == "--lcm-url" && has_value)
      a.lcm_url = argv[++i];
    else if (k == "--fifo" && has_value)
      a.fifo = std::atoi(argv[++i]);
    else
      rest.push_back(argv[i]);
  }
  setenv("SDL_VIDEODRIVER", "dummy", 0);
  if (SDL_Init(SDL_INIT_JOYSTICK) != 0) {
    std::fprintf(stderr, "stick_bench: SDL_Init: %s\n", SDL_GetError());
    return 1;
  }
  int rc = 0;
  try {
    rc = MeasureLatency(a);
  } catch (const cybercue::InputError& e) {
    std::fprintf(stderr, "stick_bench: %s\n", e.what());
    rc = 1;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  SDL_Quit();
  return rc;
}
