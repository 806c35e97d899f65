// The reader's per-sample path allocates nothing: counted with a global
// operator new (the reader's own C++ code) and SDL_SetMemoryFunctions (SDL's
// allocations), on the reader thread only, while the axis moves through a few
// hundred values and the heartbeat runs.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <thread>

#include <SDL.h>
#include <gtest/gtest.h>

#include "cybercue/stick/stick_reader.h"

namespace {

thread_local bool t_on_reader = false;  // set by the callback, which runs on the reader thread
std::atomic<bool> g_armed{false};
std::atomic<int64_t> g_cxx_allocs{0}, g_sdl_allocs{0};

void CountCxx() {
  if (t_on_reader && g_armed.load(std::memory_order_relaxed)) g_cxx_allocs.fetch_add(1, std::memory_order_relaxed);
}
void CountSdl() {
  if (t_on_reader && g_armed.load(std::memory_order_relaxed)) g_sdl_allocs.fetch_add(1, std::memory_order_relaxed);
}

SDL_malloc_func g_malloc;
SDL_calloc_func g_calloc;
SDL_realloc_func g_realloc;
SDL_free_func g_free;
void* SDLCALL CountingMalloc(size_t n) {
  CountSdl();
  return g_malloc(n);
}
void* SDLCALL CountingCalloc(size_t a, size_t b) {
  CountSdl();
  return g_calloc(a, b);
}
void* SDLCALL CountingRealloc(void* p, size_t n) {
  CountSdl();
  return g_realloc(p, n);
}
void SDLCALL PlainFree(void* p) { g_free(p); }

}  // namespace

void* operator new(size_t n) {
  CountCxx();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) {
  CountCxx();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }

namespace cybercue::stick {
namespace {

TEST(StickReaderAllocations, NoneInThePerSamplePath) {
  // Before SDL allocates anything (once: a repeated run keeps the hooks).
  static bool hooked = false;
  if (!hooked) {
    SDL_GetMemoryFunctions(&g_malloc, &g_calloc, &g_realloc, &g_free);
    ASSERT_EQ(SDL_SetMemoryFunctions(CountingMalloc, CountingCalloc, CountingRealloc, PlainFree), 0);
    hooked = true;
  }
  g_cxx_allocs = 0;
  g_sdl_allocs = 0;
  setenv("SDL_VIDEODRIVER", "dummy", 1);
  ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK), 0) << SDL_GetError();
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
  d.naxes = 2;
  d.name = "alloc stick";
  const int index = SDL_JoystickAttachVirtualEx(&d);
  ASSERT_GE(index, 0);
  SDL_Joystick* j = SDL_JoystickOpen(index);

  StickProfile p;
  p.gain_deg = 10.0;
  p.deadband = 0.1;
  std::atomic<int64_t> n{0};
  std::atomic<double> last_u{0.0};
  StickReader reader(p, [&](const transport::StickMsg& m) {
    t_on_reader = true;
    last_u.store(m.u, std::memory_order_relaxed);
    n.fetch_add(1, std::memory_order_release);
  });
  reader.Start();
  const auto wait_n = [&](int64_t k) {
    const auto guard = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (n.load(std::memory_order_acquire) < k && std::chrono::steady_clock::now() < guard)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    return n.load() >= k;
  };
  ASSERT_TRUE(wait_n(3));  // the device is open and polled
  g_armed = true;
  int changes = 0;
  for (int i = 1; i <= 300; ++i) {
    const int raw = (i * 7919) % 60000 - 30000;
    const int64_t before = n.load();
    SDL_JoystickSetVirtualAxis(j, 0, static_cast<Sint16>(raw));
    ASSERT_TRUE(wait_n(before + 1));
    ++changes;
  }
  // And some heartbeats with the stick still.
  ASSERT_TRUE(wait_n(n.load() + 10));
  g_armed = false;
  reader.Stop();
  EXPECT_EQ(changes, 300);
  EXPECT_GE(reader.status().events, 300);
  EXPECT_EQ(g_cxx_allocs.load(), 0) << "operator new on the reader thread";
  EXPECT_EQ(g_sdl_allocs.load(), 0) << "SDL allocations on the reader thread";
  SDL_JoystickClose(j);
  SDL_JoystickDetachVirtual(0);
  SDL_Quit();
}

}  // namespace
}  // namespace cybercue::stick
