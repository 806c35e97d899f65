// DrawFrame's "no allocation" claim, checked: after a few warm-up frames,
// drawing and presenting frames of every kind (run, countdown, score, stale,
// fault, long texts) makes no heap allocation -- neither in our code
// (operator new) nor inside SDL (SDL_SetMemoryFunctions, counting every
// SDL_malloc/calloc/realloc). The counters wrap libc's functions, so memory
// SDL took before they were installed is freed correctly.
#include <gtest/gtest.h>

#include <SDL.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>

#include "cybercue/display/cockpit_link.h"
#include "cybercue/display/compensatory_display.h"

namespace {
std::atomic<long> g_new{0}, g_sdl{0};
void* CountMalloc(size_t n) {
  ++g_sdl;
  return std::malloc(n);
}
void* CountCalloc(size_t n, size_t s) {
  ++g_sdl;
  return std::calloc(n, s);
}
void* CountRealloc(void* p, size_t n) {
  ++g_sdl;
  return std::realloc(p, n);
}
void CountFree(void* p) { std::free(p); }
}  // namespace

void* operator new(size_t n) {
  ++g_new;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace cybercue::display {
namespace {

TEST(DrawFrame, AllocatesNothingAfterWarmUp) {
  ASSERT_EQ(SDL_SetMemoryFunctions(CountMalloc, CountCalloc, CountRealloc, CountFree), 0);
  constexpr int W = 1280, H = 1024;
  SDL_Surface* s = SDL_CreateRGBSurfaceWithFormat(0, W, H, 32, SDL_PIXELFORMAT_ARGB8888);
  SDL_Renderer* r = SDL_CreateSoftwareRenderer(s);
  ASSERT_NE(r, nullptr);
  // Every kind of frame, so each drawing path has run once before counting.
  DisplayModel models[6];
  for (auto& m : models) {
    m.has_state = true;
    m.running = true;
    m.has_session = true;
    SetText(m.session_text, "measurement run 3 of 5 -- a long line of session text to fill the width");
    SetText(m.condition, "k1-w0.5");
    SetText(m.stick_text, "stick 'Thrustmaster T.16000M': connected (axis 0, u +1.23 deg)");
  }
  models[0].phase = transport::session_phase::kRunning;
  models[1].phase = transport::session_phase::kCountdown;
  models[1].countdown_s = 2.5;
  models[2].phase = transport::session_phase::kScore;
  models[2].score = 1.37;
  models[3].phase = transport::session_phase::kBreak;
  models[3].score = 1.2;
  models[3].countdown_s = 14;
  models[1].engaging = true;  // the countdown, then the engage ramp's GET READY
  models[4].stale = true;
  models[4].run_over = true;
  models[5].fault = true;
  SetText(models[5].fault_text, "setpoints status 0x210: the host reports a fault");
  auto frame = [&](int k) {
    DisplayModel& m = models[k % 6];
    m.e = 0.3 * std::sin(0.01 * k);
    DrawFrame(r, m, W, H);
    SDL_RenderPresent(r);
  };
  for (int k = 0; k < 24; ++k) frame(k);
  const long new0 = g_new, sdl0 = g_sdl;
  for (int k = 24; k < 240; ++k) frame(k);
  EXPECT_EQ(g_new - new0, 0) << "operator new calls while drawing";
  EXPECT_EQ(g_sdl - sdl0, 0) << "SDL allocations while drawing";

  // The link's read and the model fill, once per frame, too.
  CockpitLink link;
  transport::StateMsg st;
  st.e = 2;
  link.OnState(st, 1);
  transport::SetpointsMsg sp;
  sp.status = transport::status::kRunning | transport::status::kFault;
  link.OnSetpoints(sp, 2);
  transport::SessionMsg sm;
  sm.phase = transport::session_phase::kRunning;
  sm.text = "training run 1 of 6";
  link.OnSession(sm, 3);
  DisplayModel m;
  CockpitConsole console;
  const long new1 = g_new;
  for (int k = 0; k < 100; ++k) {
    const LinkSnapshot snap = link.Read(4 + k);
    FillModel(snap, m);
    console.Update(snap, m);
  }
  EXPECT_EQ(g_new - new1, 0);
  SDL_DestroyRenderer(r);
  SDL_FreeSurface(s);
}

}  // namespace
}  // namespace cybercue::display
