// `cybercue cockpit` end to end, headless (SDL's offscreen video driver): fed
// by a real `cybercue host` over udpm:// inside a private network namespace,
// it must show the host's last e (recovered from its screenshot's pixels and
// compared with the host's run CSV), write the timing keys, say "run ended"
// (not stale) after a normal end, and show the stale warning when the host is
// killed mid-run. Bad input: a display that cannot be opened, a display index
// SDL does not have, a stick that is not there -- one line, exit 1, nothing
// written.
#include <gtest/gtest.h>

#include <SDL.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "cybercue/display/compensatory_display.h"
#include "cybercue/io/run_csv.h"
#include "common/json_number.h"
#include "host/host_test_util.h"

namespace cybercue::display {
namespace {
using cybercue::testing::JsonNumber;
using cybercue::testing::RunInNetns;
using cybercue::testing::RunLocal;
using cybercue::testing::ScratchDir;
using cybercue::testing::Slurp;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kAngleTolDeg = 0.5;
const std::string kUrl = "'udpm://239.255.76.67:7667?ttl=0'";

// A BMP screenshot's pixels of one exact colour.
struct Picture {
  int w = 0, h = 0;
  std::vector<uint32_t> px;  // ARGB8888
  explicit Picture(const std::string& path) {
    SDL_Surface* s = SDL_LoadBMP(path.c_str());
    if (!s) return;
    SDL_Surface* c = SDL_ConvertSurfaceFormat(s, SDL_PIXELFORMAT_ARGB8888, 0);
    SDL_FreeSurface(s);
    if (!c) return;
    w = c->w;
    h = c->h;
    px.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y) std::memcpy(&px[y * w], static_cast<uint8_t*>(c->pixels) + y * c->pitch, 4 * w);
    SDL_FreeSurface(c);
  }
  std::vector<std::pair<int, int>> Find(Rgb col) const {
    std::vector<std::pair<int, int>> out;
    const uint32_t want = (uint32_t{col.r} << 16) | (uint32_t{col.g} << 8) | col.b;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if ((px[y * w + x] & 0xffffff) == want) out.emplace_back(x, y);
    return out;
  }
};

// Principal axis angle (rad, screen coordinates: positive = clockwise).
double LineAngle(const std::vector<std::pair<int, int>>& p) {
  double mx = 0, my = 0;
  for (auto [x, y] : p) mx += x, my += y;
  mx /= p.size();
  my /= p.size();
  double sxx = 0, syy = 0, sxy = 0;
  for (auto [x, y] : p) {
    sxx += (x - mx) * (x - mx);
    syy += (y - my) * (y - my);
    sxy += (x - mx) * (y - my);
  }
  return 0.5 * std::atan2(2 * sxy, sxx - syy);
}

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// A run that should show no stale warning may show one only when the state
// really stopped for over 200 ms: a host, receiver or machine stall (CI runs
// a build beside these tests), not the cockpit's judgement. So: every
// warning counted in the timing file, each backed by a measured silence of
// state over 200 ms (the receiver's arrival stamps, not the warning's clock),
// each cleared again, and none after the run's end.
void ExpectStaleOnlyAfterARealSilence(const std::string& err, const std::string& timing) {
  const int warnings = Count(err, "WARNING: STATE STALE");
  EXPECT_EQ(JsonNumber(timing, "stale_episodes"), warnings) << err;
  const double gap_us = JsonNumber(timing, "state_gap_max_us");
  EXPECT_GT(gap_us, 0) << timing;  // states came at 100 Hz: the first waited at least a tick
  if (warnings == 0) return;
  std::printf("note: %d stale warning(s); the longest silence of state in the run: %.1f ms\n", warnings, gap_us * 1e-3);
  EXPECT_GT(gap_us, 200'000) << "a stale warning without a silence over 200 ms\n" << err;
  EXPECT_EQ(Count(err, "state no longer stale"), warnings) << err;
  const auto end = err.rfind("run ended");
  if (end != std::string::npos) EXPECT_EQ(err.find("WARNING: STATE STALE", end), std::string::npos) << err;
}

// A normal run: the display ends on the host's last e, says the run ended,
// and shows no warning.
TEST(CockpitCli, ShowsTheHostsStateAndANormalEnd) {
  ScratchDir d("cockpit_e2e");
  // A constant stick of -3 deg rolls the aircraft left, so e = ft - phi ends
  // near +6.6 deg: far enough from 0 that a wrong sign or scale would show
  // (the simulated pilot keeps |e| under about 1 deg in the first seconds).
  {
    std::ofstream f(d / "stick.csv");
    f << "t,u\n";
    for (int k = 0; k < 200; ++k) f << k * 0.01 << ",-3\n";
  }
  const int rc = RunInNetns(
      "export SDL_VIDEODRIVER=offscreen\n"
      "$BIN cockpit --no-stick --lcm-url " +
          kUrl + " --duration 6 --width 800 --height 600 --timing-out " + d / "t.json" + " --screenshot " +
          d / "end.bmp" + " 2> " +
          d / "cockpit.err & C=$!\n"
              // It listens once it names its renderer.
              "for i in $(seq 200); do grep -q renderer " +
          d / "cockpit.err" +
          " && break; sleep 0.05; done\n"
          "$BIN host --condition k1-w0.5 --stick " +
          d / "stick.csv" + " --no-platform --duration 2 --lcm-url " + kUrl + " --csv " + d / "run.csv" +
          " > /dev/null 2> " +
          d / "host.err || exit 10\n"
              "wait $C\n",
      d / "run.sh");
  const std::string err = Slurp(d / "cockpit.err");
  ASSERT_EQ(rc, 0) << err << Slurp(d / "host.err");
  EXPECT_TRUE(Has(err, "run started")) << err;
  EXPECT_TRUE(Has(err, "run ended")) << err;
  EXPECT_TRUE(Has(err, "timing:")) << err;

  // The timing file has the required keys, and it saw the run's states: 200
  // ticks at 100 Hz (UDP on loopback; allow a few lost).
  const std::string j = Slurp(d / "t.json");
  ExpectStaleOnlyAfterARealSilence(err, j);
  for (const char* key : {"\"state_to_present_us\"", "\"frame_period_us\"", "\"missed_vsyncs\"", "\"render_cpu_us\"",
                          "\"refresh_hz\"", "\"p50\"", "\"p99\"", "\"max\""})
    EXPECT_TRUE(Has(j, key)) << key << "\n" << j;
  const double received = JsonNumber(j, "states_received");
  EXPECT_GE(received, 190);
  EXPECT_LE(received, 200);

  // After the run's end the last frame's line is neutral: level, in its dim
  // colour, not frozen at the last e; no RUN cue, no warning box.
  const auto run = io::ReadRunCsv(d / "run.csv");
  ASSERT_EQ(run.size(), 200u);
  ASSERT_GT(run.e.back() / kDeg, 3.0);  // a frozen line would be visibly tilted
  const Picture pic(d / "end.bmp");
  ASSERT_EQ(pic.w, 800);
  ASSERT_EQ(pic.h, 600);
  EXPECT_TRUE(pic.Find(colour::kTargetLine).empty()) << "a live line after the run's end";
  const auto idle = pic.Find(colour::kTargetLineIdle);
  ASSERT_GT(idle.size(), 500u);
  EXPECT_NEAR(LineAngle(idle) / kDeg, 0.0, kAngleTolDeg);
  EXPECT_TRUE(pic.Find(colour::kRunCue).empty());
  EXPECT_TRUE(pic.Find(colour::kWarningBox).empty());
  EXPECT_FALSE(pic.Find(colour::kAircraft).empty());
  EXPECT_EQ(JsonNumber(j, "last_frame_state_seq"), -1);
}

// Mid-run (the cockpit stopped by SIGTERM while the host tracks): the last
// frame's line shows the e of the state the cockpit names, compared with that
// row of the host's run CSV within 0.5 deg, right end down for e > 0.
TEST(CockpitCli, LiveFrameShowsTheHostsState) {
  ScratchDir d("cockpit_live");
  {
    std::ofstream f(d / "stick.csv");
    f << "t,u\n";
    for (int k = 0; k < 400; ++k) f << k * 0.01 << ",-3\n";
  }
  const int rc = RunInNetns(
      "export SDL_VIDEODRIVER=offscreen\n"
      "$BIN cockpit --no-stick --lcm-url " +
          kUrl + " --duration 20 --width 800 --height 600 --timing-out " + d / "t.json" + " --screenshot " +
          d / "live.bmp" + " 2> " +
          d / "cockpit.err & C=$!\n"
              "for i in $(seq 200); do grep -q renderer " +
          d / "cockpit.err" +
          " && break; sleep 0.05; done\n"
          "$BIN host --condition k1-w0.5 --stick " +
          d / "stick.csv" + " --no-platform --duration 4 --lcm-url " + kUrl + " --csv " + d / "run.csv" +
          " > /dev/null 2> " +
          d / "host.err & H=$!\n"
              "for i in $(seq 200); do grep -q 'run started' " +
          d / "cockpit.err" +
          " && break; sleep 0.05; done\n"
          "sleep 1.5\n"
          "kill -TERM $C; wait $C || exit 11\n"
          "wait $H || exit 10\n",
      d / "run.sh");
  const std::string err = Slurp(d / "cockpit.err");
  ASSERT_EQ(rc, 0) << err << Slurp(d / "host.err");
  const std::string j = Slurp(d / "t.json");
  const double seq = JsonNumber(j, "last_frame_state_seq");
  const auto run = io::ReadRunCsv(d / "run.csv");
  ASSERT_EQ(run.size(), 400u);
  ASSERT_GE(seq, 0) << "the cockpit stopped mid-run, its line live\n" << j << err;
  ASSERT_LT(seq, 400);
  const double e_deg = run.e[static_cast<size_t>(seq)] / kDeg;
  ASSERT_GT(e_deg, 1.0) << "at row " << seq;  // positive e: the line's right end must be down
  const Picture pic(d / "live.bmp");
  ASSERT_EQ(pic.w, 800);
  const auto line = pic.Find(colour::kTargetLine);
  ASSERT_GT(line.size(), 500u);
  EXPECT_NEAR(LineAngle(line) / kDeg, e_deg, kAngleTolDeg) << "row " << seq;
  EXPECT_FALSE(pic.Find(colour::kRunCue).empty());
}

// The host dies mid-run (kill -9): within 200 ms the display warns, the
// console says so, and the last frame has the warning box.
TEST(CockpitCli, StaleWarningWhenTheHostDies) {
  ScratchDir d("cockpit_stale");
  const int rc = RunInNetns(
      "export SDL_VIDEODRIVER=offscreen\n"
      "$BIN cockpit --no-stick --lcm-url " +
          kUrl + " --duration 6 --width 800 --height 600 --screenshot " + d / "end.bmp" + " 2> " +
          d / "cockpit.err & C=$!\n"
              // It listens once it names its renderer.
              "for i in $(seq 200); do grep -q renderer " +
          d / "cockpit.err" +
          " && break; sleep 0.05; done\n"
          "$BIN host --condition k1-w0.5 --stick pilot --no-platform --duration 30 --lcm-url " +
          kUrl + " > /dev/null 2> " +
          d / "host.err & H=$!\n"
              "for i in $(seq 200); do grep -q 'run started' " +
          d / "cockpit.err" +
          " && break; sleep 0.05; done\n"
          "sleep 0.5\n"
          "kill -9 $H; wait $H 2>/dev/null\n"
          "wait $C\n",
      d / "run.sh");
  const std::string err = Slurp(d / "cockpit.err");
  ASSERT_EQ(rc, 0) << err;
  EXPECT_TRUE(Has(err, "run started")) << err;
  EXPECT_TRUE(Has(err, "WARNING: STATE STALE")) << err;
  EXPECT_FALSE(Has(err, "run ended")) << err;
  const Picture pic(d / "end.bmp");
  ASSERT_EQ(pic.w, 800);
  // A big red box with white text.
  EXPECT_GT(pic.Find(colour::kWarningBox).size(), 800u * 600u / 10);
  EXPECT_FALSE(pic.Find(colour::kWarningText).empty());
  EXPECT_FALSE(pic.Find(colour::kRunCue).empty());  // the run had not ended
}

// A host fault: `host --stick lcm` with nobody publishing a stick faults
// (stick_lost) and parks. The cockpit names the fault and does not call the
// silence after the safe park "stale".
TEST(CockpitCli, HostFaultIsShown) {
  ScratchDir d("cockpit_fault");
  const int rc = RunInNetns(
      "export SDL_VIDEODRIVER=offscreen\n"
      "$BIN cockpit --no-stick --lcm-url " +
          kUrl + " --duration 5 --width 800 --height 600 --screenshot " + d / "end.bmp" + " --timing-out " +
          d / "t.json" + " 2> " +
          d / "cockpit.err & C=$!\n"
              "for i in $(seq 200); do grep -q renderer " +
          d / "cockpit.err" +
          " && break; sleep 0.05; done\n"
          "$BIN host --condition k1-w0.5 --stick lcm --no-platform --duration 20 --stick-loss park --stick-loss-s 0.3 "
          "--lcm-url " +
          kUrl + " > /dev/null 2> " +
          d / "host.err\n"
              "HRC=$?\n"
              "wait $C || exit 20\n"
              "exit $HRC\n",
      d / "run.sh");
  const std::string err = Slurp(d / "cockpit.err");
  EXPECT_EQ(rc, 3) << "the host's fault exit code\n" << Slurp(d / "host.err");
  EXPECT_TRUE(Has(err, "WARNING: HOST FAULT: fault 6 (stick_lost)")) << err;
  EXPECT_TRUE(Has(err, "the host sees no valid stick")) << err;
  ExpectStaleOnlyAfterARealSilence(err, Slurp(d / "t.json"));
  const Picture pic(d / "end.bmp");
  ASSERT_EQ(pic.w, 800);
  EXPECT_GT(pic.Find(colour::kWarningBox).size(), 800u * 600u / 10);
  EXPECT_TRUE(pic.Find(colour::kRunCue).empty());  // the run is over
}

// SIGTERM and SIGINT end the loop cleanly: exit 0, the timing file and the
// screenshot written.
TEST(CockpitCli, SignalsEndCleanly) {
  for (const char* sig : {"TERM", "INT"}) {
    ScratchDir d(std::string("cockpit_sig") + sig);
    const int rc = RunLocal(
        "SDL_VIDEODRIVER=offscreen $BIN cockpit --no-stick --lcm-url memq:// --width 320 "
        "--height 240 --timing-out " +
            d / "t.json" + " --screenshot " + d / "s.bmp" + " 2> " +
            d / "err & C=$!\n"
                // The handlers are in place once it names its renderer.
                "for i in $(seq 200); do grep -q renderer " +
            d / "err" +
            " && break; sleep 0.05; done\n"
            "sleep 0.3; kill -" +
            sig + " $C; wait $C\n",
        d / "run.sh");
    EXPECT_EQ(rc, 0) << sig << ": " << Slurp(d / "err");
    EXPECT_TRUE(Has(Slurp(d / "t.json"), "\"frame_period_us\"")) << sig;
    EXPECT_EQ(Picture(d / "s.bmp").w, 320) << sig;
  }
}

// A display that cannot be opened: exit 1, one line naming the display and
// the driver, no timing file.
TEST(CockpitCli, DisplayThatCannotBeOpened) {
  ScratchDir d("cockpit_bad_display");
  const int rc = RunLocal(
      "SDL_VIDEODRIVER=nonexistent $BIN cockpit --no-stick --lcm-url memq:// --duration 1 "
      "--timing-out " +
          d / "t.json" + " --screenshot " + d / "s.bmp" + " 2> " + d / "err",
      d / "run.sh");
  EXPECT_EQ(rc, 1);
  const std::string err = Slurp(d / "err");
  EXPECT_EQ(Lines(err), 1) << err;
  EXPECT_TRUE(Has(err, "cannot open the display")) << err;
  EXPECT_TRUE(Has(err, "nonexistent")) << err;
  EXPECT_FALSE(std::filesystem::exists(d / "t.json"));
  EXPECT_FALSE(std::filesystem::exists(d / "s.bmp"));
}

// --display N beyond what SDL sees (the offscreen driver has one).
TEST(CockpitCli, DisplayIndexOutOfRange) {
  ScratchDir d("cockpit_bad_index");
  const int rc = RunLocal(
      "SDL_VIDEODRIVER=offscreen $BIN cockpit --no-stick --lcm-url memq:// --duration 1 "
      "--display 7 --timing-out " +
          d / "t.json" + " 2> " + d / "err",
      d / "run.sh");
  EXPECT_EQ(rc, 1);
  const std::string err = Slurp(d / "err");
  EXPECT_EQ(Lines(err), 1) << err;
  EXPECT_TRUE(Has(err, "--display 7")) << err;
  EXPECT_TRUE(Has(err, "sees 1 display")) << err;
  EXPECT_FALSE(std::filesystem::exists(d / "t.json"));
}

// A stick profile naming a joystick that is not there (this machine has
// none): one line saying what SDL does see, nothing written.
TEST(CockpitCli, NoJoystick) {
  ScratchDir d("cockpit_no_stick");
  { std::ofstream(d / "stick.yaml") << "device: \"Thrustmaster\"\ngain: 10\n"; }
  const int rc = RunLocal("SDL_VIDEODRIVER=offscreen $BIN cockpit --stick-profile " + d / "stick.yaml" +
                              " --lcm-url memq:// --duration 1 --timing-out " + d / "t.json" + " 2> " + d / "err",
                          d / "run.sh");
  EXPECT_EQ(rc, 1);
  const std::string err = Slurp(d / "err");
  EXPECT_EQ(Lines(err), 1) << err;
  EXPECT_TRUE(Has(err, "Thrustmaster")) << err;
  EXPECT_TRUE(Has(err, "SDL sees")) << err;
  EXPECT_FALSE(std::filesystem::exists(d / "t.json"));
}

// Flags that make no sense together or out of range.
TEST(CockpitCli, BadFlags) {
  ScratchDir d("cockpit_bad_flags");
  struct Case {
    std::string args, expect;
  };
  for (const Case& c :
       {Case{"--lcm-url memq:// --duration 1", "--stick-profile"},
        Case{"--no-stick --lcm-url memq:// --duration -2", "--duration"},
        Case{"--no-stick --lcm-url memq:// --frames 0", "--frames"},
        Case{"--no-stick --lcm-url memq:// --out x.yaml", "--out"},
        Case{"--no-stick --lcm-url memq:// --duration 1 --timing-out /nonexistent-dir/t.json", "--timing-out"}}) {
    const int rc = RunLocal("SDL_VIDEODRIVER=offscreen $BIN cockpit " + c.args + " 2> " + d / "err", d / "run.sh");
    EXPECT_EQ(rc, 1) << c.args;
    const std::string err = Slurp(d / "err");
    EXPECT_EQ(Lines(err), 1) << c.args << ": " << err;
    EXPECT_TRUE(Has(err, c.expect)) << c.args << ": " << err;
  }
}

}  // namespace
}  // namespace cybercue::display
