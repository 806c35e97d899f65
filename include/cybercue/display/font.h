#pragma once
// A 5x7 bitmap font for printable ASCII (32..126), with one row of descender
// below the baseline for g j p q y (so a glyph box is 5x8), drawn as filled squares
// with SDL_RenderFillRects, so the display needs no font library. The glyphs
// were drawn for this project (HD44780-style shapes) and are placed in the
// public domain. One text cell is 6x9 font pixels (the 5x8 glyph box plus
// one column and one row of spacing); `scale` screen pixels per font pixel.
//
// Drawing runs once per frame: no allocation (in our code or in SDL, after
// its command buffers have grown over the first frames; a test counts), no
// locks.
#include <cstdint>
#include <string_view>

struct SDL_Renderer;

namespace cybercue::display {

inline constexpr int kGlyphW = 5, kGlyphH = 8;  // font pixels (row 7: descenders only)
inline constexpr int kCellW = 6, kCellH = 9;    // advance per character / line
inline constexpr int kFirstGlyph = 32, kLastGlyph = 126;

// Row r (0 = top) of the glyph for `c`, bit 4 = leftmost column. Characters
// outside 32..126 are drawn as '?'.
uint8_t GlyphRow(char c, int r) noexcept;

// Width and height in screen pixels of `text` on one line at `scale`.
inline int TextWidth(std::string_view text, int scale) noexcept {
  return text.empty() ? 0 : (static_cast<int>(text.size()) * kCellW - 1) * scale;
}
inline int TextHeight(int scale) noexcept { return kGlyphH * scale; }

// Draws `text` with its top-left corner at (x, y), in the renderer's current
// draw colour. Returns the number of font pixels drawn (runs of them in a
// row are drawn as one rectangle).
int DrawText(SDL_Renderer* r, int x, int y, int scale, std::string_view text) noexcept;
// Same, horizontally centred on cx.
int DrawTextCentred(SDL_Renderer* r, int cx, int y, int scale, std::string_view text) noexcept;

}  // namespace cybercue::display
