#include "cybercue/display/window.h"

#include <SDL.h>

#include <cstdio>
#include <string>

#include "cybercue/error.h"

namespace cybercue::display {
namespace {

std::string DriverHint() {
  const char* env = SDL_getenv("SDL_VIDEODRIVER");
  return env && *env ? std::string(env) : std::string("default");
}

}  // namespace

Window::Window(const WindowOptions& o) {
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0)
    throw InputError("cannot open the display (SDL video driver \"" + DriverHint() + "\"): " + SDL_GetError());
  driver_ = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "?";
  auto fail = [&](const std::string& what) {
    const std::string err = SDL_GetError();
    if (renderer_) SDL_DestroyRenderer(renderer_);
    if (window_) SDL_DestroyWindow(window_);
    renderer_ = nullptr;
    window_ = nullptr;
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw InputError(what + err);
  };
  const int displays = SDL_GetNumVideoDisplays();
  if (displays < 1) fail("cannot open the display (SDL video driver \"" + driver_ + "\"): no display: ");
  if (o.display >= 0 && o.display >= displays) {
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw InputError(
        "--display " + std::to_string(o.display) + ": SDL (video driver \"" + driver_ + "\") sees " +
        std::to_string(displays) +
        (displays == 1 ? " display (index 0)" : " displays (indices 0.." + std::to_string(displays - 1) + ")"));
  }
  if (o.display < -1) {
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw InputError("--display " + std::to_string(o.display) + ": must be a display index >= 0");
  }
  if (o.width < 16 || o.height < 16) {
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw InputError("window size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": must be at least 16x16");
  }
  display_index_ = o.display >= 0 ? o.display : 0;
  const int pos = o.display >= 0 ? static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(o.display))
                                 : static_cast<int>(SDL_WINDOWPOS_CENTERED);
  Uint32 flags = SDL_WINDOW_SHOWN | SDL_WINDOW_ALLOW_HIGHDPI;
  if (o.fullscreen) flags |= SDL_WINDOW_FULLSCREEN_DESKTOP;
  window_ = SDL_CreateWindow(o.title.c_str(), pos, pos, o.width, o.height, flags);
  if (!window_)
    fail("cannot open a window on display " + std::to_string(display_index_) + " (SDL video driver \"" + driver_ +
         "\"): ");
  if (!o.software) {
    renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_ACCELERATED | SDL_RENDERER_PRESENTVSYNC);
  } else {
    // Asked for software: draw into the window's own framebuffer, not SDL's
    // emulation of one through an OpenGL texture (which adds an upload and,
    // on some drivers, a wait for vsync inside every present). Drivers
    // without a framebuffer of their own need the emulation: retry with it.
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
    renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_SOFTWARE);
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, nullptr);
  }
  if (!renderer_) renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_SOFTWARE);
  if (!renderer_) fail("cannot create a renderer (SDL video driver \"" + driver_ + "\"): ");
  SDL_RendererInfo info{};
  if (SDL_GetRendererInfo(renderer_, &info) == 0) {
    renderer_name_ = info.name ? info.name : "?";
    accelerated_ = (info.flags & SDL_RENDERER_ACCELERATED) != 0;
    vsync_ = accelerated_ && (info.flags & SDL_RENDERER_PRESENTVSYNC) != 0;
  }
  const int idx = SDL_GetWindowDisplayIndex(window_);
  if (idx >= 0) display_index_ = idx;
  SDL_DisplayMode mode{};
  if (SDL_GetCurrentDisplayMode(display_index_, &mode) == 0 && mode.refresh_rate > 0) {
    refresh_hz_ = mode.refresh_rate;
    refresh_known_ = true;
  }
}

Window::~Window() {
  if (renderer_) SDL_DestroyRenderer(renderer_);
  if (window_) SDL_DestroyWindow(window_);
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

void Window::OutputSize(int& w, int& h) const {
  if (SDL_GetRendererOutputSize(renderer_, &w, &h) != 0) SDL_GetWindowSize(window_, &w, &h);
}

void Window::SaveScreenshot(const std::string& path) const {
  int w = 0, h = 0;
  OutputSize(w, h);
  SaveRendererBmp(renderer_, w, h, path);
}

void SaveRendererBmp(SDL_Renderer* r, int w, int h, const std::string& path) {
  SDL_Surface* s = SDL_CreateRGBSurfaceWithFormat(0, w, h, 32, SDL_PIXELFORMAT_ARGB8888);
  if (!s) throw InputError("--screenshot " + path + ": " + SDL_GetError());
  if (SDL_RenderReadPixels(r, nullptr, SDL_PIXELFORMAT_ARGB8888, s->pixels, s->pitch) != 0) {
    const std::string err = SDL_GetError();
    SDL_FreeSurface(s);
    throw InputError("--screenshot " + path + ": cannot read the pixels: " + err);
  }
  const std::string tmp = path + ".tmp";
  const int rc = SDL_SaveBMP(s, tmp.c_str());
  SDL_FreeSurface(s);
  if (rc != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = rc != 0 ? SDL_GetError() : "cannot rename the temporary file";
    std::remove(tmp.c_str());
    throw InputError("--screenshot " + path + ": " + err);
  }
}

}  // namespace cybercue::display
