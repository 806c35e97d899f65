#pragma once
// The cockpit's window: SDL_CreateWindow + SDL_CreateRenderer, hardware
// accelerated with vsync where available, else SDL's software renderer.
// Not real-time code: construct once, before the frame loop.
#include <string>

struct SDL_Window;
struct SDL_Renderer;

namespace cybercue::display {

struct WindowOptions {
  bool fullscreen = false;          // SDL_WINDOW_FULLSCREEN_DESKTOP on the chosen display
  int display = -1;                 // SDL display index; -1: SDL's default placement
  int width = 1280, height = 1024;  // windowed size, pixels
  std::string title = "cybercue cockpit";
  bool software = false;  // skip the accelerated renderer (benchmarks, tests) and
                          // draw into the window's own framebuffer
};

class Window {
 public:
  // Initialises SDL's video subsystem (reference counted by SDL). Throws
  // InputError, one line:
  //   "cannot open the display (SDL video driver "<name>"): <SDL_GetError()>"
  //   "--display N: SDL sees K display(s) (0..K-1)"
  explicit Window(const WindowOptions& o);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  SDL_Window* window() const { return window_; }
  SDL_Renderer* renderer() const { return renderer_; }
  // The renderer's output size in pixels (may differ from the window's size
  // in points on high-DPI screens).
  void OutputSize(int& w, int& h) const;
  // Refresh rate of the window's display from SDL_GetCurrentDisplayMode; 60
  // when SDL does not know it (refresh_known() false).
  double refresh_hz() const { return refresh_hz_; }
  bool refresh_known() const { return refresh_known_; }
  // True when SDL_RenderPresent waits for the vertical blank (an accelerated
  // renderer that reports SDL_RENDERER_PRESENTVSYNC). Otherwise the caller
  // must pace frames itself.
  bool vsync() const { return vsync_; }
  bool accelerated() const { return accelerated_; }
  const std::string& renderer_name() const { return renderer_name_; }
  const std::string& video_driver() const { return driver_; }
  int display_index() const { return display_index_; }

  // Saves what has been drawn since the last present (call after drawing,
  // before SDL_RenderPresent) as a BMP. Throws InputError naming the file.
  void SaveScreenshot(const std::string& path) const;

 private:
  SDL_Window* window_ = nullptr;
  SDL_Renderer* renderer_ = nullptr;
  double refresh_hz_ = 60.0;
  bool refresh_known_ = false;
  bool vsync_ = false;
  bool accelerated_ = false;
  int display_index_ = 0;
  std::string renderer_name_, driver_;
};

// Saves the current render target of `r` (w x h pixels) as a BMP, through a
// temporary file renamed into place. Throws InputError naming the file.
void SaveRendererBmp(SDL_Renderer* r, int w, int h, const std::string& path);

}  // namespace cybercue::display
