// Calibration driven like an operator would: prompts read from a pipe, the
// virtual joystick moved to the position each prompt asks for, Enter typed
// into another pipe. The written profile must map the ends to +-gain and the
// rest position to 0; bad sessions write nothing.
#include <unistd.h>

#include <ext/stdio_filebuf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <future>
#include <istream>
#include <string>

#include <SDL.h>
#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/stick/calibration.h"
#include "cybercue/stick/stick_profile.h"

namespace cybercue::stick {
namespace {

using cybercue::testing::TempDir;

constexpr double kTol = 1e-12;  // deg

class Calibration : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("SDL_VIDEODRIVER", "dummy", 1);
    ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK), 0) << SDL_GetError();
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
    d.naxes = 3;
    d.name = "calibration stick";
    const int index = SDL_JoystickAttachVirtualEx(&d);
    ASSERT_GE(index, 0) << SDL_GetError();
    j_ = SDL_JoystickOpen(index);
    ASSERT_NE(j_, nullptr);
    ASSERT_EQ(pipe(in_), 0);
    ASSERT_EQ(pipe(out_), 0);
  }
  void TearDown() override {
    if (in_[1] >= 0) close(in_[1]);
    if (out_[0] >= 0) close(out_[0]);
    SDL_JoystickClose(j_);
    while (SDL_NumJoysticks() > 0 && SDL_JoystickIsVirtual(0)) SDL_JoystickDetachVirtual(0);
    SDL_Quit();
  }

  void Set(int a0, int a1, int a2) {
    SDL_JoystickSetVirtualAxis(j_, 0, static_cast<Sint16>(a0));
    SDL_JoystickSetVirtualAxis(j_, 1, static_cast<Sint16>(a1));
    SDL_JoystickSetVirtualAxis(j_, 2, static_cast<Sint16>(a2));
  }
  // Reads prompt lines until one contains `text`; false at end of output.
  bool WaitPrompt(const std::string& text) {
    for (;;) {
      std::string line;
      char c;
      while (read(out_[0], &c, 1) == 1) {
        line += c;
        if (c == '\n') break;
      }
      if (line.empty()) return false;
      transcript_ += line;
      if (line.find(text) != std::string::npos) return true;
    }
  }
  void Enter() { ASSERT_EQ(write(in_[1], "\n", 1), 1); }
  void EndInput() {
    close(in_[1]);
    in_[1] = -1;
  }

  // Runs CalibrateToFile on its own thread, reading in_[0] and writing out_[1].
  std::future<StickProfile> Run(CalibrationOptions o, const std::string& path) {
    const int in_fd = in_[0], out_fd = out_[1];
    return std::async(std::launch::async, [o, path, in_fd, out_fd] {
      __gnu_cxx::stdio_filebuf<char> buf(in_fd, std::ios::in);
      std::istream in(&buf);
      std::FILE* out = fdopen(out_fd, "w");
      struct Close {
        std::FILE* f;
        ~Close() { std::fclose(f); }  // ends the prompt stream: WaitPrompt returns false
      } close_out{out};
      return CalibrateToFile(o, path, in, out);
    });
  }

  SDL_Joystick* j_ = nullptr;
  int in_[2] = {-1, -1}, out_[2] = {-1, -1};
  std::string transcript_;
};

TEST_F(Calibration, ScriptedSessionMapsTheEndsToPlusMinusGain) {
  TempDir dir;
  const std::string path = dir / "stick.yaml";
  CalibrationOptions o;
  o.gain_deg = 12.0;
  o.deadband = 0.05;
  o.centre_window_ns = 50'000'000;
  auto result = Run(o, path);

  // Axis 1 is the roll axis, wired so that right gives negative raw values
  // (the calibration must set invert); axes 0 and 2 cross-talk a little.
  ASSERT_TRUE(WaitPrompt("Step 1 of 3"));
  Set(300, -700, -100);  // at rest
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 2 of 3"));
  Set(1500, -30000, 200);  // full right, held at Enter
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 3 of 3"));
  Set(-900, 28000, -400);  // full left
  Enter();
  const StickProfile p = result.get();
  EXPECT_TRUE(WaitPrompt("Wrote " + path)) << transcript_;

  EXPECT_EQ(p.axis, 1);  // the largest excursion
  EXPECT_EQ(p.centre, -700);
  EXPECT_EQ(p.min, -30000);
  EXPECT_EQ(p.max, 28000);
  EXPECT_TRUE(p.invert);
  // The file holds the same profile, and maps as the operator moved the stick.
  const StickProfile q = LoadStickProfile(path);
  EXPECT_EQ(q.axis, 1);
  EXPECT_EQ(q.centre, -700);
  EXPECT_EQ(q.min, -30000);
  EXPECT_EQ(q.max, 28000);
  EXPECT_EQ(q.invert, true);
  EXPECT_EQ(q.gain_deg, 12.0);
  EXPECT_EQ(q.deadband, 0.05);
  EXPECT_NEAR(MapAxis(q, -30000), 12.0, kTol);  // full right -> +gain
  EXPECT_NEAR(MapAxis(q, 28000), -12.0, kTol);  // full left  -> -gain
  EXPECT_NEAR(MapAxis(q, -700), 0.0, kTol);     // rest -> 0
  // The device is recorded by its exact GUID.
  char guid[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(j_), guid, sizeof guid);
  EXPECT_EQ(q.device, guid);
}

TEST_F(Calibration, GivenAxisAndNonInvertedWiring) {
  TempDir dir;
  const std::string path = dir / "stick.yaml";
  CalibrationOptions o;
  o.axis = 2;  // even though axis 0 moves more
  o.device = "calibration";
  o.centre_window_ns = 20'000'000;
  auto result = Run(o, path);
  ASSERT_TRUE(WaitPrompt("Step 1 of 3"));
  Set(0, 0, 50);
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 2 of 3"));
  Set(32767, 0, 20050);
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 3 of 3"));
  Set(-32768, 0, -9950);
  Enter();
  const StickProfile p = result.get();
  EXPECT_EQ(p.axis, 2);
  EXPECT_FALSE(p.invert);
  EXPECT_EQ(p.device, "calibration");
  EXPECT_EQ(p.centre, 50);
  EXPECT_NEAR(MapAxis(p, 20050), 10.0, kTol);  // default gain 10
  EXPECT_NEAR(MapAxis(p, -9950), -10.0, kTol);
  EXPECT_NEAR(MapAxis(p, 5050), 2.5, kTol);  // a quarter of the way up: 5000 / 20000
}

TEST_F(Calibration, AStickThatDidNotMoveWritesNothing) {
  TempDir dir;
  const std::string path = dir / "stick.yaml";
  CalibrationOptions o;
  o.centre_window_ns = 20'000'000;
  auto result = Run(o, path);
  ASSERT_TRUE(WaitPrompt("Step 1 of 3"));
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 2 of 3"));
  Set(0, 2000, 0);  // barely moved
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 3 of 3"));
  Set(0, -1000, 0);
  Enter();
  try {
    result.get();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("calibration: axis 1 moved only"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(Calibration, EndOfInputAbortsAndWritesNothing) {
  TempDir dir;
  const std::string path = dir / "stick.yaml";
  CalibrationOptions o;
  o.centre_window_ns = 20'000'000;
  auto result = Run(o, path);
  ASSERT_TRUE(WaitPrompt("Step 1 of 3"));
  Enter();
  ASSERT_TRUE(WaitPrompt("Step 2 of 3"));
  EndInput();  // Ctrl-D
  try {
    result.get();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("input ended during step 2"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(Calibration, NoMatchingJoystickNamesWhatSdlSees) {
  CalibrationOptions o;
  o.device = "Gamma";
  std::istringstream in("\n\n\n");
  try {
    Calibrate(o, in, stdout);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("calibration: no joystick matches 'Gamma'; SDL sees 1: 'calibration stick' (GUID ", 0), 0u) << m;
  }
}

}  // namespace
}  // namespace cybercue::stick
