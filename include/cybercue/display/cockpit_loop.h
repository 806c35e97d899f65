// The cockpit's render loop: once per frame, the NEWEST state from a
// CockpitLink (a seqlock, no queue) -> DisplayModel -> DrawFrame -> present,
// with the frame's timing recorded.
//
// Frames follow the display's vertical blank when the renderer waits for it.
// Without that wait (software renderers, SDL's offscreen driver, and drivers
// that report vsync and do not wait, which the first kVsyncProbe frames
// reveal), frames are paced at the refresh rate on absolute CLOCK_MONOTONIC
// deadlines, never bursting to catch up.
//
// Not a real-time tick: SDL's event queue, the renderer and the console
// allocate. What is timed per frame is read-state -> draw -> present.
#ifndef CYBERCUE_DISPLAY_COCKPIT_LOOP_H_
#define CYBERCUE_DISPLAY_COCKPIT_LOOP_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "cybercue/display/cockpit_link.h"
#include "cybercue/display/compensatory_display.h"
#include "cybercue/display/window.h"
#include "cybercue/rt/timing_stats.h"

namespace cybercue::display {

struct CockpitLoopOptions {
  double duration_s = -1.0;  // > 0: end after this long; otherwise until stop, SDL_QUIT or `frames`
  int64_t frames = -1;       // > 0: end after this many frames
};

struct CockpitLoopHooks {
  // Called before each frame's timed part with the model the frame will draw
  // (the stick's status line, for instance) and CLOCK_MONOTONIC now.
  std::function<void(DisplayModel& model, int64_t now_ns)> before_frame;
  // One console line (the loop's own notes and the CockpitConsole's changes).
  std::function<void(const char* line)> say;
};

// What a loop measured. Frame 0 (the renderer's warm-up) is left out of
// render_cpu; frame_period restarts when pacing takes over.
struct CockpitLoopStats {
  int64_t frames = 0;
  int64_t states_shown = 0;  // frames that showed a state not shown before
  int64_t missed = 0;        // frame periods longer than 1.5 refresh periods
  double elapsed_s = 0.0;
  double refresh_hz = 0.0;
  bool paced = false;  // frames paced by the loop (no waiting vsync)
  int64_t stale_episodes = 0;
  rt::Histogram state_to_present;  // arrival of a new state -> its present, ns
  rt::Histogram frame_period;      // present -> present, ns
  rt::Histogram render_cpu;        // the timed part's thread CPU, ns
  DisplayModel model;              // what the last frame drew
};

// Runs frames until `stop` is non-zero, SDL_QUIT, or the options' end.
// `fault_names` names the host's fault codes on the warning box.
CockpitLoopStats RunCockpitLoop(Window& win, CockpitLink& link, FaultNameFn fault_names, const CockpitLoopOptions& o,
                                const CockpitLoopHooks& hooks, const std::atomic<int>& stop);

// The one-line timing summary the cockpit prints at exit (`extra` appended,
// e.g. the stick's event->publish figures).
std::string CockpitTimingLine(const CockpitLoopStats& s, const LinkSnapshot& last, const std::string& extra);

// The --timing-out JSON: frames, duration_s, refresh_hz, refresh_known,
// renderer, video_driver, vsync_reported, paced, states_received,
// states_shown, stale_episodes, last_frame_state_seq, state_gap_max_us,
// state_to_present_us, frame_period_us, missed_vsyncs, render_cpu_us, and
// `extra_member` (a whole `"key": value` member) when not empty.
std::string CockpitTimingJson(const CockpitLoopStats& s, const Window& win, const LinkSnapshot& last,
                              const std::string& extra_member);

}  // namespace cybercue::display

#endif  // CYBERCUE_DISPLAY_COCKPIT_LOOP_H_
