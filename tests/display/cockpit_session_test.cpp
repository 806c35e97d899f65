// The session -> cockpit path end to end: this test publishes session_t
// messages over udpm:// (in a private network namespace) to a real
// `cybercue cockpit --software` process, whose last frame must be, pixel for
// pixel, the frame DrawFrame draws in-process for the model those messages
// describe (same software rasteriser), and must differ from the frame without
// the session.
#include <gtest/gtest.h>

#include <SDL.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "cybercue/display/compensatory_display.h"
#include "cybercue/transport/lcm_bus.h"
#include "host/host_test_util.h"

namespace cybercue::display {
namespace {
using cybercue::testing::ScratchDir;
using cybercue::testing::Slurp;

constexpr int kW = 640, kH = 480;
const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

std::vector<uint32_t> Pixels(SDL_Surface* s) {
  SDL_Surface* c = SDL_ConvertSurfaceFormat(s, SDL_PIXELFORMAT_ARGB8888, 0);
  std::vector<uint32_t> px(static_cast<size_t>(c->w) * c->h);
  for (int y = 0; y < c->h; ++y)
    for (int x = 0; x < c->w; ++x) {
      uint32_t p;
      std::memcpy(&p, static_cast<uint8_t*>(c->pixels) + y * c->pitch + 4 * x, 4);
      px[y * c->w + x] = p & 0xffffff;
    }
  SDL_FreeSurface(c);
  return px;
}

std::vector<uint32_t> Render(const DisplayModel& m) {
  SDL_Surface* s = SDL_CreateRGBSurfaceWithFormat(0, kW, kH, 32, SDL_PIXELFORMAT_ARGB8888);
  SDL_Renderer* r = SDL_CreateSoftwareRenderer(s);
  DrawFrame(r, m, kW, kH);
  SDL_RenderPresent(r);
  auto px = Pixels(s);
  SDL_DestroyRenderer(r);
  SDL_FreeSurface(s);
  return px;
}

TEST(CockpitSession, CountdownFrameMatchesTheModel) {
  ASSERT_TRUE(cybercue::testing::EnterPrivateNetns());
  ScratchDir d("cockpit_session");
  const std::string cmd = std::string("SDL_VIDEODRIVER=offscreen ") + CYBERCUE_BIN +
                          " cockpit --no-stick --software --lcm-url '" + kUrl + "' --duration 3 --width " +
                          std::to_string(kW) + " --height " + std::to_string(kH) + " --screenshot " + d / "end.bmp" +
                          " 2> " + d / "err";
  std::atomic<bool> done{false};
  int rc = -1;
  std::thread child([&] {
    rc = std::system(cmd.c_str());
    done = true;
  });
  transport::SessionMsg m;
  m.phase = transport::session_phase::kCountdown;
  m.subject = "S3";
  m.condition = "k1-w0.5";
  m.kind = transport::session_kind::kMeasurement;
  m.run = 2;
  m.runs = 5;
  m.countdown_s = 2.4;
  m.score = NAN;
  m.text = "measurement run 2 of 5";
  {
    transport::LcmBus bus(kUrl);
    while (!done) {
      m.utime =
          std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
              .count();
      ++m.seq;
      bus.Publish(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  child.join();
  ASSERT_EQ(rc, 0) << Slurp(d / "err");
  SDL_Surface* shot = SDL_LoadBMP((d / "end.bmp").c_str());
  ASSERT_NE(shot, nullptr) << SDL_GetError();
  ASSERT_EQ(shot->w, kW);
  ASSERT_EQ(shot->h, kH);
  const auto got = Pixels(shot);
  SDL_FreeSurface(shot);

  // The model the messages describe, as CockpitLink + FillModel must build it.
  DisplayModel want;
  want.has_session = true;
  want.phase = m.phase;
  want.kind = m.kind;
  want.run = m.run;
  want.runs = m.runs;
  want.countdown_s = m.countdown_s;
  want.score = m.score;
  SetText(want.session_text, m.text.c_str());
  SetText(want.condition, m.condition.c_str());
  SetText(want.stick_text, "display only (--no-stick)");
  const auto expect = Render(want);
  size_t differ = 0;
  for (size_t i = 0; i < got.size(); ++i) differ += got[i] != expect[i];
  EXPECT_EQ(differ, 0u);

  // And the session made a visible difference: the countdown is drawn.
  DisplayModel none = want;
  none.has_session = false;
  const auto without = Render(none);
  size_t changed = 0;
  for (size_t i = 0; i < got.size(); ++i) changed += got[i] != without[i];
  EXPECT_GT(changed, 1000u);
  size_t countdown = 0;
  const uint32_t c =
      (uint32_t{colour::kCountdown.r} << 16) | (uint32_t{colour::kCountdown.g} << 8) | colour::kCountdown.b;
  for (uint32_t p : got) countdown += p == c;
  EXPECT_GT(countdown, 500u);  // the big "3" and "GET READY"
}

// The engage ramp through the real cockpit: the session says RUNNING, the
// host publishes ENGAGING setpoints at 100 Hz and no state yet. The last
// frame holds GET READY, has no RUN cue and a neutral line, and equals the
// model with `engaging` set, pixel for pixel.
TEST(CockpitSession, EngageRampHoldsGetReady) {
  ASSERT_TRUE(cybercue::testing::EnterPrivateNetns());
  ScratchDir d("cockpit_engage");
  const std::string cmd = std::string("SDL_VIDEODRIVER=offscreen ") + CYBERCUE_BIN +
                          " cockpit --no-stick --software --lcm-url '" + kUrl + "' --duration 3 --width " +
                          std::to_string(kW) + " --height " + std::to_string(kH) + " --screenshot " + d / "end.bmp" +
                          " 2> " + d / "err";
  std::atomic<bool> done{false};
  int rc = -1;
  std::thread child([&] {
    rc = std::system(cmd.c_str());
    done = true;
  });
  transport::SessionMsg m;
  m.phase = transport::session_phase::kRunning;
  m.subject = "S3";
  m.condition = "k1-w0.5";
  m.kind = transport::session_kind::kMeasurement;
  m.run = 2;
  m.runs = 5;
  m.score = 1.5;  // the last completed run's, as the session sends it
  m.text = "measurement run 2 of 5";
  transport::SetpointsMsg sp;
  sp.status = transport::status::kEngaging;
  {
    transport::LcmBus bus(kUrl);
    for (int k = 0; !done; ++k) {
      if (k % 10 == 0) {
        ++m.seq;
        bus.Publish(m);
      }
      ++sp.seq;
      bus.Publish(sp);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  child.join();
  ASSERT_EQ(rc, 0) << Slurp(d / "err");
  SDL_Surface* shot = SDL_LoadBMP((d / "end.bmp").c_str());
  ASSERT_NE(shot, nullptr) << SDL_GetError();
  const auto got = Pixels(shot);
  SDL_FreeSurface(shot);
  EXPECT_EQ(Slurp(d / "err").find("run started"), std::string::npos) << "a run started without tracking";

  DisplayModel want;
  want.has_session = true;
  want.phase = m.phase;
  want.kind = m.kind;
  want.run = m.run;
  want.runs = m.runs;
  want.score = NAN;  // no SCORE phase seen: not this run's
  want.engaging = true;
  SetText(want.session_text, m.text.c_str());
  SetText(want.condition, m.condition.c_str());
  SetText(want.stick_text, "display only (--no-stick)");
  const auto expect = Render(want);
  size_t differ = 0;
  for (size_t i = 0; i < got.size(); ++i) differ += got[i] != expect[i];
  EXPECT_EQ(differ, 0u);
  auto count = [&](Rgb c) {
    const uint32_t v = (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | c.b;
    size_t n = 0;
    for (uint32_t p : got) n += p == v;
    return n;
  };
  EXPECT_EQ(count(colour::kRunCue), 0u);
  EXPECT_EQ(count(colour::kTargetLine), 0u);
  EXPECT_GT(count(colour::kTargetLineIdle), 500u);
  EXPECT_GT(count(colour::kCountdown), 200u);  // GET READY
}

}  // namespace
}  // namespace cybercue::display
