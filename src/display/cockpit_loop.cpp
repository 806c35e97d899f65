#include "cybercue/display/cockpit_loop.h"

#include <time.h>

#include <SDL.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>

#include "cybercue/rt/rt_loop.h"

namespace cybercue::display {
namespace {

constexpr int kVsyncProbe = 10;  // frames that tell whether present waits for vsync

int64_t ThreadCpuNs() noexcept {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// Frame pacing: the vsync probe, and absolute deadlines once pacing is on.
class FramePacer {
 public:
  FramePacer(int64_t period_ns, bool paced, int64_t start_ns) : period_ns_(period_ns), paced_(paced), next_(start_ns) {}
  bool paced() const { return paced_; }

  // Paced: sleeps to the next deadline (a late frame moves the deadline to
  // now, so it never bursts to catch up); returns early on a stop signal.
  void Wait(const std::atomic<int>& stop) {
    if (!paced_) return;
    next_ += period_ns_;
    const int64_t now = rt::MonotonicNs();
    if (next_ < now) next_ = now;
    timespec ts{static_cast<time_t>(next_ / 1000000000LL), static_cast<long>(next_ % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR &&
           stop.load(std::memory_order_relaxed) == 0) {
    }
  }

  // After a present at t1: records the period, counts a missed vsync (over
  // 1.5 periods), and while probing, switches to pacing when most of the
  // first kVsyncProbe presents returned in under half a period. True when
  // pacing took over at this frame.
  bool OnPresent(int64_t t1, CockpitLoopStats& s) {
    bool switched = false;
    if (last_present_ >= 0) {
      const int64_t p = t1 - last_present_;
      s.frame_period.Record(p);
      if (p * 2 > period_ns_ * 3) ++s.missed;
      if (!paced_ && s.frame_period.count() <= kVsyncProbe) {
        if (p * 2 < period_ns_) ++fast_presents_;
        if (s.frame_period.count() == kVsyncProbe && fast_presents_ > kVsyncProbe / 2) {
          paced_ = switched = true;
          next_ = t1;
          s.frame_period.Clear();
          s.missed = 0;
        }
      }
    }
    last_present_ = t1;
    return switched;
  }

 private:
  int64_t period_ns_;
  bool paced_;
  int64_t next_;
  int64_t last_present_ = -1;
  int fast_presents_ = 0;  // of the first kVsyncProbe periods, those under half a refresh period
};

std::string HistText(const rt::Histogram& x) {
  char b[128];
  std::snprintf(b, sizeof b, "p50 %.1f p99 %.1f max %.1f", x.PercentileUs(0.5), x.PercentileUs(0.99), x.max_us());
  return b;
}

}  // namespace

CockpitLoopStats RunCockpitLoop(Window& win, CockpitLink& link, FaultNameFn fault_names, const CockpitLoopOptions& o,
                                const CockpitLoopHooks& hooks, const std::atomic<int>& stop) {
  auto say = [&](const char* line) {
    if (hooks.say) hooks.say(line);
  };
  CockpitLoopStats s;
  SDL_Renderer* ren = win.renderer();
  s.refresh_hz = win.refresh_hz();
  const int64_t period_ns = std::llround(1e9 / s.refresh_hz);
  const int64_t start_ns = rt::MonotonicNs();
  const int64_t end_ns = o.duration_s > 0 ? start_ns + std::llround(o.duration_s * 1e9) : INT64_MAX;
  FramePacer pacer(period_ns, !win.vsync(), start_ns);
  char line[256];
  std::snprintf(line, sizeof line, "display %d, %s renderer, SDL video driver %s, %.0f Hz%s, %s", win.display_index(),
                win.renderer_name().c_str(), win.video_driver().c_str(), s.refresh_hz,
                win.refresh_known() ? "" : " (refresh unknown, assumed)",
                pacer.paced() ? "frames paced by the cockpit (no vsync)" : "vsync");
  say(line);
  CockpitConsole console;  // what the console last said, so it speaks on changes only
  int64_t last_count = 0;
  bool quit = false;
  while (!quit && stop.load(std::memory_order_relaxed) == 0) {
    pacer.Wait(stop);
    SDL_Event ev;
    while (SDL_PollEvent(&ev))
      if (ev.type == SDL_QUIT) quit = true;
    if (hooks.before_frame) hooks.before_frame(s.model, rt::MonotonicNs());

    // ---- Timed: newest state -> draw -> present. ----
    const int64_t cpu0 = ThreadCpuNs();
    const int64_t t0 = rt::MonotonicNs();
    const LinkSnapshot snap = link.Read(t0);
    FillModel(snap, s.model, fault_names);
    int w = 0, h = 0;
    win.OutputSize(w, h);
    DrawFrame(ren, s.model, w, h);
    SDL_RenderPresent(ren);
    const int64_t t1 = rt::MonotonicNs();
    s.render_cpu.Record(ThreadCpuNs() - cpu0);
    if (s.frames == 0) s.render_cpu.Clear();  // frame 0: the renderer's warm-up (shaders, first allocations)
    if (pacer.OnPresent(t1, s))
      say("the renderer's present did not wait for vsync; pacing frames at the refresh rate instead");
    if (snap.has_state && snap.state.count != last_count) {
      s.state_to_present.Record(t1 - snap.state.arrival_ns);
      last_count = snap.state.count;
      ++s.states_shown;
    }
    ++s.frames;
    for (int i = 0, n = console.Update(snap, s.model); i < n; ++i) say(console.line(i));
    if ((o.frames > 0 && s.frames >= o.frames) || t1 >= end_ns) break;
  }
  s.elapsed_s = (rt::MonotonicNs() - start_ns) * 1e-9;
  s.paced = pacer.paced();
  s.stale_episodes = console.stale_episodes();
  return s;
}

std::string CockpitTimingLine(const CockpitLoopStats& s, const LinkSnapshot& last, const std::string& extra) {
  const int64_t states_received = last.has_state ? last.state.count : 0;
  char b[1024];
  std::snprintf(b, sizeof b,
                "timing: %lld frames in %.1f s at %.0f Hz (%s); state->present us %s over %lld states shown of %lld "
                "received; frame period us %s; %lld missed vsyncs; render CPU us %s; %lld stale warnings, longest "
                "state silence in a run %.1f ms",
                static_cast<long long>(s.frames), s.elapsed_s, s.refresh_hz, s.paced ? "paced" : "vsync",
                HistText(s.state_to_present).c_str(), static_cast<long long>(s.states_shown),
                static_cast<long long>(states_received), HistText(s.frame_period).c_str(),
                static_cast<long long>(s.missed), HistText(s.render_cpu).c_str(),
                static_cast<long long>(s.stale_episodes), last.state_gap_max_ns * 1e-6);
  return b + extra;
}

std::string CockpitTimingJson(const CockpitLoopStats& s, const Window& win, const LinkSnapshot& last,
                              const std::string& extra_member) {
  const int64_t states_received = last.has_state ? last.state.count : 0;
  auto fixed3 = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.3f", v);
    return std::string(b);
  };
  auto boolean = [](bool v) { return std::string(v ? "true" : "false"); };
  std::string j = "{\n";
  j += "  \"frames\": " + std::to_string(s.frames) + ",\n";
  j += "  \"duration_s\": " + fixed3(s.elapsed_s) + ",\n";
  j += "  \"refresh_hz\": " + fixed3(s.refresh_hz) + ",\n";
  j += "  \"refresh_known\": " + boolean(win.refresh_known()) + ",\n";
  j += "  \"renderer\": \"" + win.renderer_name() + "\",\n";
  j += "  \"video_driver\": \"" + win.video_driver() + "\",\n";
  j += "  \"vsync_reported\": " + boolean(win.vsync()) + ",\n";
  j += "  \"paced\": " + boolean(s.paced) + ",\n";
  j += "  \"states_received\": " + std::to_string(states_received) + ",\n";
  j += "  \"states_shown\": " + std::to_string(s.states_shown) + ",\n";
  // Stale warnings said, and the longest silence of state during a run (by
  // the receiver's arrival stamps): a warning with a silence under 200 ms
  // would be a defect; one over it is a host, network or machine stall.
  j += "  \"stale_episodes\": " + std::to_string(s.stale_episodes) + ",\n";
  // The state the last frame's line showed (none: the line was neutral).
  j += "  \"last_frame_state_seq\": " + std::to_string(s.model.state_seq) + ",\n";
  j += "  \"state_gap_max_us\": " + std::to_string(last.state_gap_max_ns / 1000) + ",\n";
  j += "  " + rt::HistogramJsonMember("state_to_present_us", s.state_to_present) + ",\n";
  j += "  " + rt::HistogramJsonMember("frame_period_us", s.frame_period) + ",\n";
  j += "  \"missed_vsyncs\": " + std::to_string(s.missed) + ",\n";
  j += "  " + rt::HistogramJsonMember("render_cpu_us", s.render_cpu);
  if (!extra_member.empty()) j += ",\n  " + extra_member;
  j += "\n}\n";
  return j;
}

}  // namespace cybercue::display
