// Drawing of the compensatory display (see the header for what and why).
#include "cybercue/display/compensatory_display.h"

#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "cybercue/display/font.h"

namespace cybercue::display {

void SetText(char (&dst)[kModelTextMax], const char* src) noexcept {
  if (!src) src = "";
  std::strncpy(dst, src, kModelTextMax - 1);
  dst[kModelTextMax - 1] = '\0';
}

Layout MakeLayout(int width, int height) noexcept {
  Layout l;
  l.cx = 0.5 * width;
  l.cy = 0.5 * height;
  l.unit = std::min(width, height);
  l.line_half_len = 0.40 * l.unit;  // stays on screen at any angle
  l.line_half_w = std::max(1.0, 0.004 * l.unit);
  l.wing_inner = 0.035 * l.unit;
  l.wing_outer = 0.16 * l.unit;
  l.wing_half_h = std::max(1.5, 0.008 * l.unit);  // thicker than the line: it reads on top of it
  l.dot_radius = std::max(2.0, 0.012 * l.unit);
  return l;
}

Segment TargetLine(const Layout& l, double e) noexcept {
  const double c = std::cos(e) * l.line_half_len, s = std::sin(e) * l.line_half_len;
  // Clockwise on screen for e > 0: with y pointing down, +sin e moves the
  // right end down.
  return Segment{Point{l.cx - c, l.cy - s}, Point{l.cx + c, l.cy + s}};
}

void TargetLineQuad(const Layout& l, double e, Point (&q)[4]) noexcept {
  const Segment s = TargetLine(l, e);
  // Unit normal to the line, times half the thickness.
  const double nx = -std::sin(e) * l.line_half_w, ny = std::cos(e) * l.line_half_w;
  q[0] = {s.left.x + nx, s.left.y + ny};
  q[1] = {s.right.x + nx, s.right.y + ny};
  q[2] = {s.right.x - nx, s.right.y - ny};
  q[3] = {s.left.x - nx, s.left.y - ny};
}

namespace {

void SetColour(SDL_Renderer* r, Rgb c) noexcept { SDL_SetRenderDrawColor(r, c.r, c.g, c.b, 255); }

SDL_Vertex Vertex(Point p, Rgb c) noexcept {
  SDL_Vertex v{};
  v.position = SDL_FPoint{static_cast<float>(p.x), static_cast<float>(p.y)};
  v.color = SDL_Color{c.r, c.g, c.b, 255};
  return v;
}

void FillQuad(SDL_Renderer* r, const Point (&q)[4], Rgb c) noexcept {
  const SDL_Vertex v[4] = {Vertex(q[0], c), Vertex(q[1], c), Vertex(q[2], c), Vertex(q[3], c)};
  const int idx[6] = {0, 1, 2, 0, 2, 3};
  SDL_RenderGeometry(r, nullptr, v, 4, idx, 6);
}

void FillDisc(SDL_Renderer* r, Point c, double radius, Rgb col) noexcept {
  constexpr int kSeg = 48;
  SDL_Vertex v[kSeg + 1];
  int idx[kSeg * 3];
  v[0] = Vertex(c, col);
  for (int i = 0; i < kSeg; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kSeg;
    v[i + 1] = Vertex(Point{c.x + radius * std::cos(a), c.y + radius * std::sin(a)}, col);
    idx[3 * i] = 0;
    idx[3 * i + 1] = i + 1;
    idx[3 * i + 2] = (i + 1) % kSeg + 1;
  }
  SDL_RenderGeometry(r, nullptr, v, kSeg + 1, idx, kSeg * 3);
}

void FillRect(SDL_Renderer* r, double x0, double y0, double x1, double y1, Rgb c) noexcept {
  SetColour(r, c);
  const SDL_FRect rect{static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1 - x0),
                       static_cast<float>(y1 - y0)};
  SDL_RenderFillRectF(r, &rect);
}

// Text in `c` at a scale; returns the text's height.
int Text(SDL_Renderer* r, int cx, int y, int scale, const char* s, Rgb c) noexcept {
  SetColour(r, c);
  DrawTextCentred(r, cx, y, scale, s);
  return TextHeight(scale);
}

// The largest integer scale at which `s` fits in `max_w` pixels, capped.
int FitScale(const char* s, int max_w, int cap) noexcept {
  int scale = std::max(1, cap);
  while (scale > 1 && TextWidth(s, scale) > max_w) --scale;
  return scale;
}

}  // namespace

void DrawFrame(SDL_Renderer* r, const DisplayModel& m, int width, int height) noexcept {
  const Layout l = MakeLayout(width, height);
  SDL_SetRenderDrawBlendMode(r, SDL_BLENDMODE_NONE);
  SetColour(r, colour::kBackground);
  SDL_RenderClear(r);

  // The target line (level until the first state arrives), then the fixed
  // aircraft symbol on top of it.
  Point q[4];
  TargetLineQuad(l, m.has_state ? m.e : 0.0, q);
  FillQuad(r, q, colour::kTargetLine);
  // Whole pixels, mirror images of each other about the centre.
  const double wi = std::round(l.wing_inner), wo = std::round(l.wing_outer), wh = std::round(l.wing_half_h);
  FillRect(r, l.cx - wo, l.cy - wh, l.cx - wi, l.cy + wh, colour::kAircraft);
  FillRect(r, l.cx + wi, l.cy - wh, l.cx + wo, l.cy + wh, colour::kAircraft);
  FillDisc(r, Point{l.cx, l.cy}, l.dot_radius, colour::kAircraft);

  const int unit = static_cast<int>(l.unit);
  const int small = std::max(1, unit / 340);  // ~3 at 1024 px
  const int cx = width / 2;
  const int margin = std::max(4, unit / 40);
  char buf[2 * kModelTextMax];

  // The RUN cue: a small green marker in the top-left corner while a run goes.
  if (m.running) {
    const int sq = TextHeight(small);
    FillRect(r, margin, margin, margin + sq, margin + sq, colour::kRunCue);
    SetColour(r, colour::kRunCue);
    DrawText(r, margin + sq + small * 3, margin, small, "RUN");
  }

  // The session's line at the top; the countdown, score, break above and
  // below the symbol.
  if (m.has_session) {
    int y = margin;
    if (m.session_text[0]) y += Text(r, cx, y, FitScale(m.session_text, width - 2 * margin, small), m.session_text, colour::kText) + 2 * small;
    if (m.condition[0] && m.phase != transport::session_phase::kRunning) {
      std::snprintf(buf, sizeof buf, "condition %s", m.condition);
      Text(r, cx, y, FitScale(buf, width - 2 * margin, std::max(1, small - 1)), buf, colour::kText);
    }
    const int above = static_cast<int>(l.cy - 0.30 * l.unit);
    const int below = static_cast<int>(l.cy + 0.24 * l.unit);
    using namespace transport::session_phase;
    switch (m.phase) {
      case kCountdown: {
        const int secs = static_cast<int>(std::ceil(std::max(0.0, m.countdown_s)));
        std::snprintf(buf, sizeof buf, "%d", secs);
        Text(r, cx, above, std::max(2, unit / 60), buf, colour::kCountdown);
        Text(r, cx, below, small * 2, "GET READY", colour::kCountdown);
        break;
      }
      case kScore:
      case kBreak:
      case kDone:
        if (std::isfinite(m.score)) {
          std::snprintf(buf, sizeof buf, "SCORE %.2f DEG", m.score);
          Text(r, cx, above, FitScale(buf, width - 2 * margin, small * 3), buf, colour::kCountdown);
        }
        if (m.phase == kBreak) {
          std::snprintf(buf, sizeof buf, "BREAK %d S", static_cast<int>(std::ceil(std::max(0.0, m.countdown_s))));
          Text(r, cx, below, small * 2, buf, colour::kText);
        } else if (m.phase == kDone) {
          Text(r, cx, below, small * 2, "SESSION COMPLETE", colour::kText);
        }
        break;
      case kPaused: Text(r, cx, above, small * 3, "PAUSED", colour::kCountdown); break;
      case kAborted: Text(r, cx, above, small * 3, "RUN ABORTED", colour::kStick); break;
      case kWaiting: Text(r, cx, above, small * 2, "WAITING FOR THE OPERATOR", colour::kText); break;
      default: break;
    }
  }

  // Bottom: the stick's status (left) and a status line (centre).
  const int bottom = height - margin - TextHeight(small);
  if (m.stick_text[0]) {
    SetColour(r, m.stick_warning ? colour::kStick : colour::kText);
    DrawText(r, margin, bottom, small, m.stick_text);
  }
  if (m.status_text[0]) Text(r, cx, bottom - 3 * TextHeight(small), small, m.status_text, colour::kText);

  // The warning: a red box across the lower part of the screen, big white
  // text. Drawn last so nothing covers it.
  if (m.stale || m.fault) {
    const char* title = m.fault && m.stale ? "HOST FAULT - NO STATE" : m.fault ? "HOST FAULT" : "NO STATE FROM HOST";
    const char* detail = m.fault ? (m.fault_text[0] ? m.fault_text : "the host reports a fault")
                                 : "state messages stopped during the run";
    const int big = FitScale(title, static_cast<int>(0.8 * width), std::max(2, unit / 110));
    const int det = FitScale(detail, static_cast<int>(0.8 * width), small);
    const int pad = big * 3;
    const int box_h = TextHeight(big) + TextHeight(det) + 3 * pad;
    const int y0 = static_cast<int>(l.cy + 0.12 * l.unit);
    FillRect(r, 0.08 * width, y0, 0.92 * width, y0 + box_h, colour::kWarningBox);
    Text(r, cx, y0 + pad, big, title, colour::kWarningText);
    Text(r, cx, y0 + 2 * pad + TextHeight(big), det, detail, colour::kWarningText);
  }
}

}  // namespace cybercue::display
