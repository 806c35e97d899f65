#pragma once
// The pilot's compensatory display of the seed's Fig. 5, drawn into any
// SDL_Renderer of any size: a FIXED aircraft symbol (two wings and a centre
// dot) at the centre of the screen, and the TARGET LINE through the centre,
// rotated about the centre by the current tracking error e = ft - phi.
// Nothing else moves. Around the run it shows the session's countdown, a
// small RUN cue while the host is tracking, the score after a run, the
// session's text line, the stick's status, and a big warning when the state
// is stale or the host reports a fault.
//
// Honesty rules (what the pilot sees is what the host is doing):
//   - the RUN cue and the live (white) line only while the host steps the
//     run and its state is fresh; during the engage ramp "GET READY" holds,
//     after the run's end (parking) "END OF RUN";
//   - outside that the line is NEUTRAL: level, in a dim grey, never frozen at
//     an old e;
//   - the score is drawn once, with one rounding (FormatScore), and only for
//     a run that ended with a score (the link gives NaN after an abort);
//   - only what the newest messages carry is drawn (no condition name kept
//     from an earlier message).
//
// Sign convention (section 4 of the seed: the pilot minimises e "by
// counteracting the rotation of the target line with respect to the aircraft
// symbol"; positive roll phi is right wing down, and positive stick u rolls
// the aircraft right):
//   the target line is drawn rotated CLOCKWISE, as the pilot sees the screen,
//   by e. Positive e (the target is banked further right than the aircraft)
//   puts the line's right end BELOW the centre; the pilot rolls right (u > 0),
//   phi grows, e shrinks and the line turns back onto the wings. With ft = 0
//   the line is exactly an inside-out artificial horizon (roll right: the
//   line's right end rises). In SDL's screen coordinates (x right, y down) the
//   line's right end is at centre + L (cos e, sin e).
//
// Units: e in rad. Sizes scale with min(width, height), so any window or
// full screen gives the same picture.
#include <cstddef>
#include <cstdint>

#include "cybercue/transport/messages.h"

struct SDL_Renderer;

namespace cybercue::display {

struct Rgb {
  uint8_t r, g, b;
};
// The palette. Every element has a colour of its own, so a test can find it
// in the pixels (drawn without blending).
namespace colour {
inline constexpr Rgb kBackground{10, 12, 16};
inline constexpr Rgb kTargetLine{235, 235, 235};
inline constexpr Rgb kTargetLineIdle{88, 92, 100};  // the neutral line outside a run
inline constexpr Rgb kAircraft{255, 190, 0};
inline constexpr Rgb kText{170, 200, 230};
inline constexpr Rgb kRunCue{40, 210, 80};
inline constexpr Rgb kCountdown{120, 220, 255};
inline constexpr Rgb kStick{255, 140, 60};
inline constexpr Rgb kWarningBox{200, 20, 20};
inline constexpr Rgb kWarningText{255, 255, 255};
}  // namespace colour

inline constexpr size_t kModelTextMax = 128;  // bytes per text field, with the NUL

// Everything one frame shows. Plain data (fixed-size text), so building and
// copying it never allocates.
struct DisplayModel {
  bool has_state = false;  // a CYBERCUE_STATE of the run going arrived
  double e = 0.0;          // rad, the newest tracking error
  bool running = false;    // the host is tracking (the RUN cue)
  bool stale = false;      // a run is going and the state stopped (see cockpit_link.h)
  // The line is live (white, rotated by e) only when has_state && running &&
  // !stale; otherwise it is neutral (level, kTargetLineIdle).
  bool engaging = false;                // a run is about to start (engage ramp): "GET READY" holds
  bool run_over = false;                // the session's run is on, the host's tracking has ended (parking)
  int64_t state_seq = -1;               // tick of the state the live line shows; -1 none
  double state_t = 0.0;                 // s, its task time
  bool fault = false;                   // the host reports a fault
  char fault_text[kModelTextMax] = {};  // short reason, shown under "HOST FAULT"
  // The session (cybercue session over CYBERCUE_SESSION); has_session false:
  // none seen, nothing of it drawn.
  bool has_session = false;
  int32_t phase = transport::session_phase::kIdle;
  int32_t kind = transport::session_kind::kNone;
  int32_t run = 0, runs = 0;
  double countdown_s = 0.0;  // s
  double score = 0.0;        // deg RMS e of the run that just ended; NaN: none (drawn only when finite)
  char session_text[kModelTextMax] = {};
  char condition[kModelTextMax] = {};
  // The stick's status line ("stick unplugged"); empty: nothing shown.
  char stick_text[kModelTextMax] = {};
  bool stick_warning = false;  // draw the stick line in the warning colour
  // A line under the picture when nothing else explains it ("waiting for the
  // host"); empty: none.
  char status_text[kModelTextMax] = {};
};

// Copies `src` into a fixed text field, cut to fit. No allocation.
void SetText(char (&dst)[kModelTextMax], const char* src) noexcept;

// ---- Geometry (pure: the tests and the renderer share it). ----
struct Point {
  double x = 0, y = 0;  // screen pixels, x right, y down
};
struct Layout {
  double cx = 0, cy = 0;                  // centre of rotation = centre of the aircraft symbol
  double unit = 0;                        // min(width, height)
  double line_half_len = 0;               // target line: centre to each end
  double line_half_w = 0;                 // half its thickness
  double wing_inner = 0, wing_outer = 0;  // aircraft wings span |x - cx| in [inner, outer]
  double wing_half_h = 0;                 // half the wings' thickness
  double dot_radius = 0;                  // the centre dot
};
Layout MakeLayout(int width, int height) noexcept;

// The target line's two ends for error e (rad): `right` is the end that lies
// to the right of the centre for |e| < 90 deg, at centre + L (cos e, sin e).
struct Segment {
  Point left, right;
};
Segment TargetLine(const Layout& l, double e) noexcept;
// The line's quad (4 corners, in order) of thickness 2 line_half_w.
void TargetLineQuad(const Layout& l, double e, Point (&corners)[4]) noexcept;

// The score as the pilot sees it: "SCORE 1.44 DEG" (deg, two decimals). The
// one place the score is rounded for the display.
void FormatScore(double score_deg, char (&buf)[2 * kModelTextMax]) noexcept;

// ---- The frame's text, composed before drawing (pure: the tests read it). ----
enum class TextRole : uint8_t {
  kRunCue,         // "RUN" beside the green square
  kSessionLine,    // the top line: the session's text, or the run's label where the score shows
  kCondition,      // "condition <name>", outside a run, when the session sent a name
  kCountdown,      // the countdown's seconds
  kGetReady,       // "GET READY": the countdown and the engage ramp
  kScore,          // FormatScore
  kPhase,          // PAUSED, RUN ABORTED, END OF RUN, WAITING FOR THE OPERATOR
  kPhaseDetail,    // BREAK n S, SESSION COMPLETE
  kStick,          // the stick's status line
  kStatus,         // the status line above it
  kWarningTitle,   // the warning box's title
  kWarningDetail,  // and its detail
};
struct TextItem {
  TextRole role = TextRole::kStatus;
  Rgb colour{0, 0, 0};
  int x = 0, y = 0;  // top-left, or top-centre when centred
  int scale = 1;
  bool centred = false;
  char text[2 * kModelTextMax] = {};
};
inline constexpr int kMaxTextItems = 16;
struct FrameText {
  int n = 0;
  TextItem item[kMaxTextItems];
  // The warning box (drawn when has_box), screen pixels.
  bool has_box = false;
  int box_x0 = 0, box_y0 = 0, box_x1 = 0, box_y1 = 0;
  // The first item of a role, or nullptr.
  const TextItem* Find(TextRole r) const noexcept {
    for (int i = 0; i < n; ++i)
      if (item[i].role == r) return &item[i];
    return nullptr;
  }
};
// Every text the frame for `m` draws, with its place. Runs once per frame:
// no allocation, no locks.
void ComposeText(const DisplayModel& m, int width, int height, FrameText& out) noexcept;

// ---- Drawing. ----
// Draws one complete frame (clears to the background first) into `r`, whose
// output is width x height pixels. Does not present. Runs once per frame: no
// allocation, no locks (with SDL's software renderer not in SDL either, once
// its command buffers have grown over the first frames:
// tests/display/draw_alloc_test.cpp counts).
void DrawFrame(SDL_Renderer* r, const DisplayModel& m, int width, int height) noexcept;

}  // namespace cybercue::display
