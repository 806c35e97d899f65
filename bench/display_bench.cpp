// CPU per frame of the cockpit's compensatory display, from the start of
// drawing to SDL_RenderPresent returned -- the figure docs/performance.md
// carries. 1280x1024, a frame as a run shows it (line, symbol, RUN cue,
// session text, stick line), and one with the stale warning on top.
//   Software/Surface: SDL's software renderer into a memory surface (no
//     video driver at all).
//   Software/Window:  the software renderer of an SDL window (the cockpit's
//     fallback), SDL_VIDEODRIVER=offscreen unless set.
//   Accelerated/Window: SDL's accelerated renderer of that window when one
//     exists (on a headless machine: OpenGL on Mesa's llvmpipe, i.e. on the
//     CPU, so its process CPU time is the cost of drawing without a GPU).
#include <benchmark/benchmark.h>

#include <SDL.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "cybercue/display/compensatory_display.h"

namespace {
using namespace cybercue::display;
constexpr int kW = 1280, kH = 1024;

DisplayModel RunFrame(bool stale) {
  DisplayModel m;
  m.has_state = true;
  m.e = 4.2 * std::numbers::pi / 180.0;
  m.running = true;
  m.has_session = true;
  m.phase = cybercue::transport::session_phase::kRunning;
  SetText(m.session_text, "measurement run 3 of 5");
  SetText(m.condition, "k1-w0.5");
  SetText(m.stick_text, "stick 'Thrustmaster T.16000M': connected (axis 0, u +1.23 deg)");
  m.stale = stale;
  return m;
}

// Varies e a little per frame, as a run does.
void Loop(benchmark::State& s, SDL_Renderer* r, bool stale) {
  DisplayModel m = RunFrame(stale);
  int64_t k = 0;
  for (auto _ : s) {
    m.e = 0.1 * std::sin(0.05 * static_cast<double>(++k));
    DrawFrame(r, m, kW, kH);
    SDL_RenderPresent(r);
  }
}

void BM_SoftwareSurface(benchmark::State& s) {
  SDL_Surface* surf = SDL_CreateRGBSurfaceWithFormat(0, kW, kH, 32, SDL_PIXELFORMAT_ARGB8888);
  SDL_Renderer* r = surf ? SDL_CreateSoftwareRenderer(surf) : nullptr;
  if (!r) {
    s.SkipWithError(SDL_GetError());
    return;
  }
  Loop(s, r, s.range(0) != 0);
  SDL_DestroyRenderer(r);
  SDL_FreeSurface(surf);
}
BENCHMARK(BM_SoftwareSurface)->ArgName("stale")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void WindowBench(benchmark::State& s, Uint32 flags) {
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0) {
    s.SkipWithError(SDL_GetError());
    return;
  }
  SDL_Window* w = SDL_CreateWindow("bench", 0, 0, kW, kH, SDL_WINDOW_HIDDEN);
  // No PRESENTVSYNC: this measures the work, not the wait for the display.
  SDL_Renderer* r = w ? SDL_CreateRenderer(w, -1, flags) : nullptr;
  if (!r) {
    s.SkipWithError((std::string("no such renderer: ") + SDL_GetError()).c_str());
  } else {
    SDL_RendererInfo info{};
    SDL_GetRendererInfo(r, &info);
    s.SetLabel(std::string(info.name) + ", SDL video driver " + SDL_GetCurrentVideoDriver());
    Loop(s, r, s.range(0) != 0);
    SDL_DestroyRenderer(r);
  }
  if (w) SDL_DestroyWindow(w);
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}
void BM_SoftwareWindow(benchmark::State& s) {
  // The window's own framebuffer, not SDL's emulation of one through an
  // OpenGL texture (which would add a GL upload and its present).
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  WindowBench(s, SDL_RENDERER_SOFTWARE);
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, nullptr);
}
void BM_AcceleratedWindow(benchmark::State& s) { WindowBench(s, SDL_RENDERER_ACCELERATED); }
BENCHMARK(BM_SoftwareWindow)->ArgName("stale")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AcceleratedWindow)
    ->ArgName("stale")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->MeasureProcessCPUTime();

}  // namespace

int main(int argc, char** argv) {
  setenv("SDL_VIDEODRIVER", "offscreen", 0);  // headless unless the caller chose a driver
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
