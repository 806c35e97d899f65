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

// The largest integer scale at which `s` fits in `max_w` pixels, capped.
int FitScale(const char* s, int max_w, int cap) noexcept {
  int scale = std::max(1, cap);
  while (scale > 1 && TextWidth(s, scale) > max_w) --scale;
  return scale;
}

}  // namespace

void FormatScore(double score_deg, char (&buf)[2 * kModelTextMax]) noexcept {
  std::snprintf(buf, sizeof buf, "SCORE %.2f DEG", score_deg);
}

namespace {

TextItem& Add(FrameText& f, TextRole role, Rgb c, int x, int y, int scale, bool centred, const char* s) noexcept {
  static TextItem spare;  // never reached: a frame has fewer than kMaxTextItems texts
  TextItem& t = f.n < kMaxTextItems ? f.item[f.n++] : spare;
  t.role = role;
  t.colour = c;
  t.x = x;
  t.y = y;
  t.scale = scale;
  t.centred = centred;
  std::strncpy(t.text, s, sizeof t.text - 1);
  t.text[sizeof t.text - 1] = '\0';
  return t;
}

// "training run 3 of 6" from the session's numbers; empty without a run.
void RunLabel(const DisplayModel& m, char (&buf)[2 * kModelTextMax]) noexcept {
  using namespace transport::session_kind;
  buf[0] = '\0';
  if (m.run <= 0 || (m.kind != kTraining && m.kind != kMeasurement)) return;
  std::snprintf(buf, sizeof buf, "%s run %d of %d", m.kind == kTraining ? "training" : "measurement",
                static_cast<int>(m.run), static_cast<int>(m.runs));
}

}  // namespace

void ComposeText(const DisplayModel& m, int width, int height, FrameText& f) noexcept {
  f.n = 0;
  f.has_box = false;
  const Layout l = MakeLayout(width, height);
  const int unit = static_cast<int>(l.unit);
  const int small = std::max(1, unit / 340);  // ~3 at 1024 px
  const int cx = width / 2;
  const int margin = std::max(4, unit / 40);
  const int above = static_cast<int>(l.cy - 0.30 * l.unit);
  const int below = static_cast<int>(l.cy + 0.24 * l.unit);
  char buf[2 * kModelTextMax];
  using namespace transport::session_phase;

  if (m.running)
    Add(f, TextRole::kRunCue, colour::kRunCue, margin + TextHeight(small) + small * 3, margin, small, false, "RUN");

  // The score is drawn where the phase shows one and it is finite (the link
  // gives NaN after an abort).
  const bool score_phase = m.has_session && (m.phase == kScore || m.phase == kBreak || m.phase == kDone);
  const bool show_score = score_phase && std::isfinite(m.score);
  if (m.has_session) {
    int y = margin;
    // Where the score shows, the top line is the run's label from the
    // session's numbers, not its text (which may repeat the score in another
    // rounding): the score is on the screen once.
    const char* top = m.session_text;
    if (score_phase) {
      RunLabel(m, buf);
      top = buf;
    }
    if (top[0]) {
      const int sc = FitScale(top, width - 2 * margin, small);
      Add(f, TextRole::kSessionLine, colour::kText, cx, y, sc, true, top);
      y += TextHeight(sc) + 2 * small;
    }
    if (m.condition[0] && m.phase != kRunning) {
      std::snprintf(buf, sizeof buf, "condition %s", m.condition);
      Add(f, TextRole::kCondition, colour::kText, cx, y, FitScale(buf, width - 2 * margin, std::max(1, small - 1)),
          true, buf);
    }
    switch (m.phase) {
      case kCountdown: {
        const int secs = static_cast<int>(std::ceil(std::max(0.0, m.countdown_s)));
        std::snprintf(buf, sizeof buf, "%d", secs);
        Add(f, TextRole::kCountdown, colour::kCountdown, cx, above, std::max(2, unit / 60), true, buf);
        Add(f, TextRole::kGetReady, colour::kCountdown, cx, below, small * 2, true, "GET READY");
        break;
      }
      case kScore:
      case kBreak:
      case kDone:
        if (show_score) {
          FormatScore(m.score, buf);
          Add(f, TextRole::kScore, colour::kCountdown, cx, above, FitScale(buf, width - 2 * margin, small * 3), true,
              buf);
        }
        if (m.phase == kBreak) {
          std::snprintf(buf, sizeof buf, "BREAK %d S", static_cast<int>(std::ceil(std::max(0.0, m.countdown_s))));
          Add(f, TextRole::kPhaseDetail, colour::kText, cx, below, small * 2, true, buf);
        } else if (m.phase == kDone) {
          Add(f, TextRole::kPhaseDetail, colour::kText, cx, below, small * 2, true, "SESSION COMPLETE");
        }
        break;
      case kPaused:
        Add(f, TextRole::kPhase, colour::kCountdown, cx, above, small * 3, true, "PAUSED");
        break;
      case kAborted:
        Add(f, TextRole::kPhase, colour::kStick, cx, above, small * 3, true, "RUN ABORTED");
        break;
      case kWaiting:
        Add(f, TextRole::kPhase, colour::kText, cx, above, small * 2, true, "WAITING FOR THE OPERATOR");
        break;
      default:
        break;
    }
  }
  // Around the host's own run (with or without a session): "GET READY" holds
  // through the engage ramp, until the host tracks; "END OF RUN" once it has
  // stopped tracking and parks.
  if (!m.running && m.engaging && !f.Find(TextRole::kGetReady))
    Add(f, TextRole::kGetReady, colour::kCountdown, cx, below, small * 2, true, "GET READY");
  if (!m.running && m.run_over) Add(f, TextRole::kPhase, colour::kText, cx, above, small * 2, true, "END OF RUN");

  // Bottom: the stick's status (left) and a status line (centre).
  const int bottom = height - margin - TextHeight(small);
  if (m.stick_text[0])
    Add(f, TextRole::kStick, m.stick_warning ? colour::kStick : colour::kText, margin, bottom, small, false,
        m.stick_text);
  if (m.status_text[0])
    Add(f, TextRole::kStatus, colour::kText, cx, bottom - 3 * TextHeight(small), small, true, m.status_text);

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
    f.has_box = true;
    f.box_x0 = static_cast<int>(0.08 * width);
    f.box_y0 = y0;
    f.box_x1 = static_cast<int>(0.92 * width);
    f.box_y1 = y0 + box_h;
    Add(f, TextRole::kWarningTitle, colour::kWarningText, cx, y0 + pad, big, true, title);
    Add(f, TextRole::kWarningDetail, colour::kWarningText, cx, y0 + 2 * pad + TextHeight(big), det, true, detail);
  }
}

void DrawFrame(SDL_Renderer* r, const DisplayModel& m, int width, int height) noexcept {
  const Layout l = MakeLayout(width, height);
  SDL_SetRenderDrawBlendMode(r, SDL_BLENDMODE_NONE);
  SetColour(r, colour::kBackground);
  SDL_RenderClear(r);

  // The target line, then the fixed aircraft symbol on top of it. Live only
  // while the host tracks with fresh state; otherwise neutral: level and dim,
  // so a frozen or old e never looks like the task.
  const bool live = m.has_state && m.running && !m.stale;
  Point q[4];
  TargetLineQuad(l, live ? m.e : 0.0, q);
  FillQuad(r, q, live ? colour::kTargetLine : colour::kTargetLineIdle);
  // Whole pixels, mirror images of each other about the centre.
  const double wi = std::round(l.wing_inner), wo = std::round(l.wing_outer), wh = std::round(l.wing_half_h);
  FillRect(r, l.cx - wo, l.cy - wh, l.cx - wi, l.cy + wh, colour::kAircraft);
  FillRect(r, l.cx + wi, l.cy - wh, l.cx + wo, l.cy + wh, colour::kAircraft);
  FillDisc(r, Point{l.cx, l.cy}, l.dot_radius, colour::kAircraft);

  FrameText ft;
  ComposeText(m, width, height, ft);
  // The RUN cue: a small green square in the top-left corner beside "RUN".
  if (m.running) {
    const int unit = static_cast<int>(l.unit);
    const int small = std::max(1, unit / 340);
    const int margin = std::max(4, unit / 40);
    const int sq = TextHeight(small);
    FillRect(r, margin, margin, margin + sq, margin + sq, colour::kRunCue);
  }
  for (int i = 0; i < ft.n; ++i) {
    const TextItem& t = ft.item[i];
    if (ft.has_box && t.role == TextRole::kWarningTitle)
      FillRect(r, ft.box_x0, ft.box_y0, ft.box_x1, ft.box_y1, colour::kWarningBox);
    SetColour(r, t.colour);
    if (t.centred)
      DrawTextCentred(r, t.x, t.y, t.scale, t.text);
    else
      DrawText(r, t.x, t.y, t.scale, t.text);
  }
}

}  // namespace cybercue::display
