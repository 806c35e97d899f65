// The 5x7 glyph table (drawn for this project; public domain) and the text
// drawing on top of SDL_RenderFillRects.
#include "cybercue/display/font.h"

#include <SDL.h>

#include <array>

namespace cybercue::display {
namespace {

// Each glyph: 7 rows of 5 columns, '#' set, '.' clear, rows separated by one
// space; the letters that descend below the baseline (g j p q y) have an 8th
// row. Index = character - 32.
constexpr const char* kGlyphArt[kLastGlyph - kFirstGlyph + 1] = {
    "..... ..... ..... ..... ..... ..... .....",        // ' '
    "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..",        // !
    ".#.#. .#.#. .#.#. ..... ..... ..... .....",        // "
    ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.",        // #
    "..#.. .#### #.#.. .###. ..#.# ####. ..#..",        // $
    "##... ##..# ...#. ..#.. .#... #..## ...##",        // %
    ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#",        // &
    "..#.. ..#.. .#... ..... ..... ..... .....",        // '
    "...#. ..#.. .#... .#... .#... ..#.. ...#.",        // (
    ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",        // )
    "..... ..#.. #.#.# .###. #.#.# ..#.. .....",        // *
    "..... ..#.. ..#.. ##### ..#.. ..#.. .....",        // +
    "..... ..... ..... ..... .##.. ..#.. .#...",        // ,
    "..... ..... ..... ##### ..... ..... .....",        // -
    "..... ..... ..... ..... ..... .##.. .##..",        // .
    "..... ....# ...#. ..#.. .#... #.... .....",        // /
    ".###. #...# #..## #.#.# ##..# #...# .###.",        // 0
    "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",        // 1
    ".###. #...# ....# ...#. ..#.. .#... #####",        // 2
    "##### ...#. ..#.. ...#. ....# #...# .###.",        // 3
    "...#. ..##. .#.#. #..#. ##### ...#. ...#.",        // 4
    "##### #.... ####. ....# ....# #...# .###.",        // 5
    "..##. .#... #.... ####. #...# #...# .###.",        // 6
    "##### ....# ...#. ..#.. .#... .#... .#...",        // 7
    ".###. #...# #...# .###. #...# #...# .###.",        // 8
    ".###. #...# #...# .#### ....# ...#. .##..",        // 9
    "..... .##.. .##.. ..... .##.. .##.. .....",        // :
    "..... .##.. .##.. ..... .##.. ..#.. .#...",        // ;
    "...#. ..#.. .#... #.... .#... ..#.. ...#.",        // <
    "..... ..... ##### ..... ##### ..... .....",        // =
    ".#... ..#.. ...#. ....# ...#. ..#.. .#...",        // >
    ".###. #...# ....# ...#. ..#.. ..... ..#..",        // ?
    ".###. #...# ....# .##.# #.#.# #.#.# .###.",        // @
    ".###. #...# #...# #...# ##### #...# #...#",        // A
    "####. #...# #...# ####. #...# #...# ####.",        // B
    ".###. #...# #.... #.... #.... #...# .###.",        // C
    "###.. #..#. #...# #...# #...# #..#. ###..",        // D
    "##### #.... #.... ####. #.... #.... #####",        // E
    "##### #.... #.... ####. #.... #.... #....",        // F
    ".###. #...# #.... #.### #...# #...# .####",        // G
    "#...# #...# #...# ##### #...# #...# #...#",        // H
    ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",        // I
    "..### ...#. ...#. ...#. ...#. #..#. .##..",        // J
    "#...# #..#. #.#.. ##... #.#.. #..#. #...#",        // K
    "#.... #.... #.... #.... #.... #.... #####",        // L
    "#...# ##.## #.#.# #.#.# #...# #...# #...#",        // M
    "#...# #...# ##..# #.#.# #..## #...# #...#",        // N
    ".###. #...# #...# #...# #...# #...# .###.",        // O
    "####. #...# #...# ####. #.... #.... #....",        // P
    ".###. #...# #...# #...# #.#.# #..#. .##.#",        // Q
    "####. #...# #...# ####. #.#.. #..#. #...#",        // R
    ".#### #.... #.... .###. ....# ....# ####.",        // S
    "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",        // T
    "#...# #...# #...# #...# #...# #...# .###.",        // U
    "#...# #...# #...# #...# #...# .#.#. ..#..",        // V
    "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.",        // W
    "#...# #...# .#.#. ..#.. .#.#. #...# #...#",        // X
    "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..",        // Y
    "##### ....# ...#. ..#.. .#... #.... #####",        // Z
    ".###. .#... .#... .#... .#... .#... .###.",        // [
    "..... #.... .#... ..#.. ...#. ....# .....",        // backslash
    ".###. ...#. ...#. ...#. ...#. ...#. .###.",        // ]
    "..#.. .#.#. #...# ..... ..... ..... .....",        // ^
    "..... ..... ..... ..... ..... ..... #####",        // _
    ".#... ..#.. ...#. ..... ..... ..... .....",        // `
    "..... ..... .###. ....# .#### #...# .####",        // a
    "#.... #.... #.##. ##..# #...# #...# ####.",        // b
    "..... ..... .###. #.... #.... #...# .###.",        // c
    "....# ....# .##.# #..## #...# #...# .####",        // d
    "..... ..... .###. #...# ##### #.... .###.",        // e
    "..##. .#..# .#... ###.. .#... .#... .#...",        // f
    "..... ..... .#### #...# #...# .#### ....# .###.",  // g (descender)
    "#.... #.... #.##. ##..# #...# #...# #...#",        // h
    "..#.. ..... .##.. ..#.. ..#.. ..#.. .###.",        // i
    "...#. ..... ..##. ...#. ...#. ...#. #..#. .##..",  // j (descender)
    "#.... #.... #..#. #.#.. ##... #.#.. #..#.",        // k
    ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",        // l
    "..... ..... ##.#. #.#.# #.#.# #...# #...#",        // m
    "..... ..... #.##. ##..# #...# #...# #...#",        // n
    "..... ..... .###. #...# #...# #...# .###.",        // o
    "..... ..... ####. #...# #...# ####. #.... #....",  // p (descender)
    "..... ..... .#### #...# #...# .#### ....# ....#",  // q (descender)
    "..... ..... #.##. ##..# #.... #.... #....",        // r
    "..... ..... .###. #.... .###. ....# ####.",        // s
    ".#... .#... ###.. .#... .#... .#..# ..##.",        // t
    "..... ..... #...# #...# #...# #..## .##.#",        // u
    "..... ..... #...# #...# #...# .#.#. ..#..",        // v
    "..... ..... #...# #...# #.#.# #.#.# .#.#.",        // w
    "..... ..... #...# .#.#. ..#.. .#.#. #...#",        // x
    "..... ..... #...# #...# #...# .#### ....# .###.",  // y (descender)
    "..... ..... ##### ...#. ..#.. .#... #####",        // z
    "...#. ..#.. ..#.. .#... ..#.. ..#.. ...#.",        // {
    "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",        // |
    ".#... ..#.. ..#.. ...#. ..#.. ..#.. .#...",        // }
    "..... ..... .#... #.#.# ...#. ..... .....",        // ~
};

constexpr int kGlyphs = kLastGlyph - kFirstGlyph + 1;
using Table = std::array<std::array<uint8_t, kGlyphH>, kGlyphs>;

// Parses the art at compile time; a malformed entry fails the build.
constexpr Table Parse() {
  Table t{};
  for (int g = 0; g < kGlyphs; ++g) {
    const char* s = kGlyphArt[g];
    int rows = 0;
    while (s[rows * (kGlyphW + 1) + kGlyphW - 1] != '\0' && s[rows * (kGlyphW + 1) + kGlyphW] == ' ') ++rows;
    ++rows;
    if (rows != kGlyphH - 1 && rows != kGlyphH) throw "glyph art: 7 rows (8 with a descender)";
    for (int r = 0; r < rows; ++r) {
      uint8_t bits = 0;
      for (int c = 0; c < kGlyphW; ++c) {
        const char ch = s[r * (kGlyphW + 1) + c];
        if (ch != '#' && ch != '.') throw "glyph art: only '#' and '.'";
        bits = static_cast<uint8_t>((bits << 1) | (ch == '#' ? 1 : 0));
      }
      const char sep = s[r * (kGlyphW + 1) + kGlyphW];
      if (r + 1 < rows ? sep != ' ' : sep != '\0') throw "glyph art: rows of 5, one space apart";
      t[g][r] = bits;
    }
  }
  return t;
}
constexpr Table kTable = Parse();

}  // namespace

uint8_t GlyphRow(char c, int r) noexcept {
  const int code = static_cast<unsigned char>(c);
  const int g = (code >= kFirstGlyph && code <= kLastGlyph) ? code - kFirstGlyph : '?' - kFirstGlyph;
  if (r < 0 || r >= kGlyphH) return 0;
  return kTable[g][r];
}

int DrawText(SDL_Renderer* ren, int x, int y, int scale, std::string_view text) noexcept {
  // Each run of set pixels in a glyph row is one rectangle. SDL converts the
  // rectangles of one SDL_RenderFillRects call to floats in a temporary that
  // stays on its stack below 128 bytes and is malloc'ed above, so the calls
  // carry at most 7 rectangles: drawing text allocates nothing.
  constexpr int kBatch = 7;
  SDL_Rect rects[kBatch];
  int n = 0, squares = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const int gx = x + static_cast<int>(i) * kCellW * scale;
    for (int r = 0; r < kGlyphH; ++r) {
      const uint8_t bits = GlyphRow(text[i], r);
      for (int c = 0; c < kGlyphW;) {
        if (!(bits & (1u << (kGlyphW - 1 - c)))) {
          ++c;
          continue;
        }
        int c1 = c;
        while (c1 < kGlyphW && (bits & (1u << (kGlyphW - 1 - c1)))) ++c1;
        rects[n++] = SDL_Rect{gx + c * scale, y + r * scale, (c1 - c) * scale, scale};
        squares += c1 - c;
        c = c1;
        if (n == kBatch) {
          SDL_RenderFillRects(ren, rects, n);
          n = 0;
        }
      }
    }
  }
  if (n > 0) SDL_RenderFillRects(ren, rects, n);
  return squares;
}

int DrawTextCentred(SDL_Renderer* ren, int cx, int y, int scale, std::string_view text) noexcept {
  return DrawText(ren, cx - TextWidth(text, scale) / 2, y, scale, text);
}

}  // namespace cybercue::display
