// display::RunCockpitLoop alone, in SDL's offscreen video driver (no display
// needed): it ends after the frames asked for, paces itself when present does
// not wait for vsync (so N frames take at least N-1 refresh periods), counts
// a state once however many frames show it, and its timing JSON has the
// cockpit's keys with the counts it measured.
#include <gtest/gtest.h>

#include <SDL.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "cybercue/display/cockpit_link.h"
#include "cybercue/display/cockpit_loop.h"
#include "cybercue/display/window.h"
#include "cybercue/rt/rt_loop.h"

namespace cybercue::display {
namespace {

class CockpitLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("SDL_VIDEODRIVER", "offscreen", 1);
    WindowOptions wo;
    wo.width = 320;
    wo.height = 256;
    wo.software = true;
    win_ = std::make_unique<Window>(wo);
  }
  std::unique_ptr<Window> win_;
};

TEST_F(CockpitLoopTest, EndsAfterTheFramesAndPacesWithoutVsync) {
  constexpr int64_t kFrames = 12;
  CockpitLink link;
  CockpitLoopOptions o;
  o.frames = kFrames;
  std::vector<std::string> lines;
  CockpitLoopHooks hooks;
  hooks.say = [&](const char* l) { lines.emplace_back(l); };
  int before = 0;
  hooks.before_frame = [&](DisplayModel&, int64_t) { ++before; };
  std::atomic<int> stop{0};
  const CockpitLoopStats s = RunCockpitLoop(*win_, link, nullptr, o, hooks, stop);
  EXPECT_EQ(s.frames, kFrames);
  EXPECT_EQ(before, kFrames);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("software"), std::string::npos) << lines[0];
  if (s.paced) {
    // Absolute deadlines one refresh period apart: kFrames frames cannot end
    // sooner than kFrames - 1 periods after the first.
    const double period_s = 1.0 / s.refresh_hz;
    EXPECT_GE(s.elapsed_s, (kFrames - 1) * period_s * 0.999);
  }
  EXPECT_EQ(s.states_shown, 0);  // nothing was received
}

TEST_F(CockpitLoopTest, AStateIsCountedOnceAndTheJsonSaysSo) {
  CockpitLink link;
  transport::StateMsg m;
  m.seq = 7;
  m.t = 1.0;
  m.e = 2.0;
  link.OnState(m, rt::MonotonicNs());
  CockpitLoopOptions o;
  o.frames = 5;
  std::atomic<int> stop{0};
  const CockpitLoopStats s = RunCockpitLoop(*win_, link, nullptr, o, {}, stop);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.states_shown, 1);  // five frames showed the one state
  EXPECT_EQ(s.state_to_present.count(), 1);
  const LinkSnapshot last = link.Read(rt::MonotonicNs());
  const std::string j = CockpitTimingJson(s, *win_, last, "\"extra\": 1");
  for (const char* key :
       {"frames", "duration_s", "refresh_hz", "refresh_known", "renderer", "video_driver", "vsync_reported", "paced",
        "states_received", "states_shown", "stale_episodes", "last_frame_state_seq", "state_gap_max_us",
        "state_to_present_us", "frame_period_us", "missed_vsyncs", "render_cpu_us", "extra"})
    EXPECT_NE(j.find("\"" + std::string(key) + "\":"), std::string::npos) << key;
  EXPECT_NE(j.find("\"frames\": 5,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"states_shown\": 1,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"states_received\": 1,"), std::string::npos) << j;
  const std::string line = CockpitTimingLine(s, last, "; tail");
  EXPECT_EQ(line.rfind("timing: 5 frames in ", 0), 0u) << line;
  EXPECT_NE(line.find("over 1 states shown of 1 received"), std::string::npos) << line;
  EXPECT_EQ(line.substr(line.size() - 6), "; tail");
}

TEST_F(CockpitLoopTest, AStopSignalEndsTheLoop) {
  CockpitLink link;
  std::atomic<int> stop{0};
  CockpitLoopHooks hooks;
  int frames = 0;
  hooks.before_frame = [&](DisplayModel&, int64_t) {
    if (++frames == 3) stop.store(15);  // SIGTERM, as the cockpit's handler stores it
  };
  const CockpitLoopStats s = RunCockpitLoop(*win_, link, nullptr, {}, hooks, stop);
  EXPECT_EQ(s.frames, 3);  // the frame under way finishes; no fourth
}

}  // namespace
}  // namespace cybercue::display
