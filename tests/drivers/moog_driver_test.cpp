// The driver's state machine against the emulated base, in-process with a
// simulated clock (no sockets): the sequence of command words, the envelope
// and velocity limits of every command, and each fault path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/drivers/moog_driver.h"
#include "cybercue/drivers/moog_emulator.h"
#include "cybercue/error.h"

namespace cybercue::drivers {
namespace {

using moog::Command;
constexpr double kDt = 0.01;
constexpr int64_t kTickNs = 10'000'000;
constexpr double kTolStep = 1e-12;  // driver output: exact clamp arithmetic

platform::PoseLimits MoogLimits() {
  return config::LoadPlatformConfig(std::string(CYBERCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml").limits;
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

uint32_t W(Command c) { return static_cast<uint32_t>(c); }

// The driver ticks at 100 Hz; every tick's command goes to the emulated base
// (whose velocity check allows max(elapsed, 1/60 s) per step) and its
// feedback comes back the next tick, unless `silent`.
struct Rig {
  explicit Rig(EmulatorParams ep, DriverParams dp = {}) : base(Fill(ep)), driver(FillD(dp)) {}
  static EmulatorParams Fill(EmulatorParams p) {
    p.limits = MoogLimits();
    return p;
  }
  static DriverParams FillD(DriverParams p) {
    p.limits = MoogLimits();
    return p;
  }
  CommandRecord Tick(Request r, const washout::Pose& sp) {
    const int64_t now = k * kTickNs;
    const double t = static_cast<double>(k) * kDt;
    base.Advance(t);
    FeedbackRecord fb{now, base.Feedback()};
    const CommandRecord c = driver.Step(now, r, sp, silent ? nullptr : &fb);
    if (c.word != 0) {
      moog::CommandPacket pkt;
      pkt.word = c.word;
      washout::Pose q;
      for (int i = 0; i < 6; ++i) q[i] = c.word == W(Command::kEngage) ? 0.0 : c.pose[i];
      pkt.dof = moog::DofFromPose(q, driver.params().heave);
      base.Command(pkt, t);
    }
    words.push_back(c.word);
    cmds.push_back(c);
    ++k;
    return c;
  }
  EmulatedBase base;
  MoogDriver driver;
  bool silent = false;
  int64_t k = 0;
  std::vector<uint32_t> words;
  std::vector<CommandRecord> cmds;
};

EmulatorParams FastEngage() {
  EmulatorParams p;
  p.engage_time_s = 1.0;
  return p;
}

// A large sine on every axis, well beyond the envelope and the velocity limits.
washout::Pose Wild(double t) {
  washout::Pose q;
  for (int i = 0; i < 6; ++i) q[i] = 1.5 * std::sin(1.0 * t + i);
  return q;
}

TEST(MoogDriver, EngageRunParkKeepsEveryCommandInsideTheEnvelopeAndVelocityLimit) {
  Rig r(FastEngage());
  const auto lim = MoogLimits();
  r.Tick(Request::kEngage, washout::Pose::Zero());
  int guard = 0;
  while (r.driver.state() != DriverState::kEngaged && ++guard < 500) r.Tick(Request::kNone, washout::Pose::Zero());
  ASSERT_EQ(r.driver.state(), DriverState::kEngaged);
  for (int i = 0; i < 600; ++i) r.Tick(Request::kNone, Wild(i * kDt));
  r.Tick(Request::kPark, washout::Pose::Zero());
  guard = 0;
  while (r.driver.state() == DriverState::kParking && ++guard < 3000) r.Tick(Request::kNone, washout::Pose::Zero());
  EXPECT_EQ(r.driver.state(), DriverState::kParked);
  EXPECT_FALSE(r.driver.park_timed_out());
  EXPECT_EQ(r.base.state(), moog::State::kIdle);
  EXPECT_EQ(r.base.fault_word(), 0u) << "the emulated base faulted";
  EXPECT_EQ(r.driver.fault(), DriverFault::kNone);

  // Sequence: DOF_MODE first, then ENGAGE; no NEW_POSITION before ENGAGE; no
  // DISABLE nor RESET ever.
  EXPECT_EQ(r.words.front(), W(Command::kDofMode));
  size_t first_engage = r.words.size(), first_new = r.words.size();
  for (size_t i = 0; i < r.words.size(); ++i) {
    if (r.words[i] == W(Command::kEngage) && first_engage == r.words.size()) first_engage = i;
    if (r.words[i] == W(Command::kNewPosition) && first_new == r.words.size()) first_new = i;
    EXPECT_NE(r.words[i], W(Command::kDisable));
    EXPECT_NE(r.words[i], W(Command::kReset));
  }
  ASSERT_LT(first_engage, first_new);
  ASSERT_LT(first_new, r.words.size());
  for (size_t i = 0; i < first_engage; ++i) EXPECT_EQ(r.words[i], W(Command::kDofMode));
  // Every NEW_POSITION inside the envelope, each step within velocity_max * dt.
  int limited = 0;
  for (size_t i = first_new; i < r.cmds.size(); ++i) {
    if (r.cmds[i].word != W(Command::kNewPosition)) continue;
    for (int a = 0; a < 6; ++a) {
      EXPECT_GE(r.cmds[i].pose[a], lim.lo[a]);
      EXPECT_LE(r.cmds[i].pose[a], lim.hi[a]);
      const double prev = i == first_new ? 0.0 : r.cmds[i - 1].pose[a];
      EXPECT_LE(std::abs(r.cmds[i].pose[a] - prev), lim.vmax[a] * kDt + kTolStep);
      if (r.cmds[i].pose[a] == lim.hi[a] || r.cmds[i].pose[a] == lim.lo[a]) ++limited;
    }
  }
  EXPECT_GT(limited, 0) << "the sine never reached the envelope: the test would not see a clamp";
}

// A park after a run longer than park_timeout_s still waits for IDLE (the
// park's timer starts at the park request, not at the engage).
TEST(MoogDriver, ParkAfterALongRunWaitsForIdle) {
  Rig r(FastEngage());
  r.Tick(Request::kEngage, washout::Pose::Zero());
  while (r.driver.state() != DriverState::kEngaged && r.k < 500) r.Tick(Request::kNone, washout::Pose::Zero());
  for (int i = 0; i < 4000; ++i) r.Tick(Request::kNone, washout::Pose::Zero());  // 40 s > park_timeout_s
  r.Tick(Request::kPark, washout::Pose::Zero());
  EXPECT_EQ(r.driver.state(), DriverState::kParking);
  while (r.driver.state() == DriverState::kParking && r.k < 10000) r.Tick(Request::kNone, washout::Pose::Zero());
  EXPECT_EQ(r.driver.state(), DriverState::kParked);
  EXPECT_FALSE(r.driver.park_timed_out());
  EXPECT_EQ(r.base.state(), moog::State::kIdle);
}

TEST(MoogDriver, EngageTimesOutAtTwentySeconds) {
  EmulatorParams ep;
  ep.engage_time_s = 25.0;  // slower than the driver waits
  Rig r(ep);
  r.Tick(Request::kEngage, washout::Pose::Zero());
  while (r.driver.fault() == DriverFault::kNone && r.k < 3000) r.Tick(Request::kNone, washout::Pose::Zero());
  EXPECT_EQ(r.driver.fault(), DriverFault::kEngageTimeout);
  EXPECT_NEAR(static_cast<double>(r.k - 1) * kDt, 20.0, 2 * kDt);
  EXPECT_STREQ(DriverFaultName(r.driver.fault()), "platform_engage_timeout");
  EXPECT_EQ(r.words.back(), W(Command::kPark));
}

Rig& EngageRig(Rig& r) {
  r.Tick(Request::kEngage, washout::Pose::Zero());
  while (r.driver.state() != DriverState::kEngaged && r.k < 1000) r.Tick(Request::kNone, washout::Pose::Zero());
  return r;
}

TEST(MoogDriver, BaseFaultLatchesSendsParkAndOnlyAFault2ResetByTheOperatorClearsIt) {
  EmulatorParams ep = FastEngage();
  ep.fault_at_s = 0.5;
  Rig r(ep);
  EngageRig(r);
  ASSERT_EQ(r.driver.state(), DriverState::kEngaged);
  while (r.driver.fault() == DriverFault::kNone && r.k < 1000) r.Tick(Request::kNone, Wild(r.k * kDt) * 0.01);
  EXPECT_EQ(r.driver.fault(), DriverFault::kPlatformFault);
  EXPECT_STREQ(DriverFaultName(r.driver.fault()), "platform_fault");
  // Latched: PARK every tick, never RESET on its own, for 5 s.
  for (int i = 0; i < 500; ++i) {
    const auto c = r.Tick(Request::kNone, washout::Pose::Zero());
    ASSERT_EQ(c.word, W(Command::kPark));
    ASSERT_EQ(r.driver.state(), DriverState::kFault);
  }
  EXPECT_EQ(r.base.state(), moog::State::kFault2);
  // An engage request does not leave the fault.
  r.Tick(Request::kEngage, washout::Pose::Zero());
  EXPECT_EQ(r.driver.state(), DriverState::kFault);
  // The operator's reset: RESET until the base is IDLE with no fault word.
  r.Tick(Request::kReset, washout::Pose::Zero());
  EXPECT_EQ(r.words.back(), W(Command::kReset));
  for (int i = 0; i < 10 && r.driver.state() != DriverState::kIdle; ++i) r.Tick(Request::kNone, washout::Pose::Zero());
  EXPECT_EQ(r.driver.state(), DriverState::kIdle);
  EXPECT_EQ(r.driver.fault(), DriverFault::kNone);
  EXPECT_EQ(r.base.state(), moog::State::kIdle);
}

// FAULT_1 / FAULT_3 (and a non-zero fault word in any state) fault the
// driver; a reset request there is refused and no RESET goes out.
class MoogDriverFaultFeedback : public ::testing::TestWithParam<std::pair<uint32_t, uint32_t>> {};
TEST_P(MoogDriverFaultFeedback, FaultsAndRefusesReset) {
  DriverParams dp;
  dp.limits = MoogLimits();
  MoogDriver d(dp);
  FeedbackRecord fb;
  fb.packet.state_word = moog::kModeDof | static_cast<uint32_t>(moog::State::kIdle);
  int64_t now = 0;
  d.Step(now, Request::kEngage, washout::Pose::Zero(), &fb);
  now += kTickNs;
  fb.arrival_ns = now;
  d.Step(now, Request::kNone, washout::Pose::Zero(), &fb);
  ASSERT_EQ(d.state(), DriverState::kEngaging);
  fb.packet.state_word = moog::kModeDof | GetParam().first;
  fb.packet.fault = GetParam().second;
  now += kTickNs;
  fb.arrival_ns = now;
  auto c = d.Step(now, Request::kNone, washout::Pose::Zero(), &fb);
  EXPECT_EQ(d.fault(), DriverFault::kPlatformFault);
  EXPECT_EQ(c.word, W(Command::kPark));
  now += kTickNs;
  c = d.Step(now, Request::kReset, washout::Pose::Zero(), nullptr);
  EXPECT_EQ(c.word, W(Command::kPark));
  EXPECT_EQ(d.resets_refused(), 1);
}
INSTANTIATE_TEST_SUITE_P(All, MoogDriverFaultFeedback,
                         ::testing::Values(std::pair<uint32_t, uint32_t>{8, 0}, std::pair<uint32_t, uint32_t>{10, 0},
                                           std::pair<uint32_t, uint32_t>{2, moog::kFaultWatchdog}),
                         [](const auto& info) {
                           return "state" + std::to_string(info.param.first) + "_fault" +
                                  std::to_string(info.param.second);
                         });

TEST(MoogDriver, SilentFeedbackFaultsAfterTheConfiguredTime) {
  DriverParams dp;
  dp.feedback_timeout_s = 0.3;
  Rig r(FastEngage(), dp);
  EngageRig(r);
  ASSERT_EQ(r.driver.state(), DriverState::kEngaged);
  r.silent = true;
  const int64_t k0 = r.k;
  while (r.driver.fault() == DriverFault::kNone && r.k < k0 + 200) r.Tick(Request::kNone, washout::Pose::Zero());
  EXPECT_EQ(r.driver.fault(), DriverFault::kFeedbackLost);
  EXPECT_STREQ(DriverFaultName(r.driver.fault()), "platform_feedback_lost");
  // The last feedback arrived at tick k0 - 1; the fault is the first tick past 0.3 s.
  EXPECT_NEAR(static_cast<double>(r.k - k0) * kDt, 0.3, 2 * kDt);
  EXPECT_EQ(r.words.back(), W(Command::kPark));
}

TEST(MoogDriver, DisableOnlyOnTheEmergencyRequestAndLatched) {
  Rig r(FastEngage());
  EngageRig(r);
  for (uint32_t w : r.words) EXPECT_NE(w, W(Command::kDisable));
  r.Tick(Request::kEmergencyDisable, washout::Pose::Zero());
  EXPECT_EQ(r.words.back(), W(Command::kDisable));
  r.Tick(Request::kEngage, washout::Pose::Zero());
  r.Tick(Request::kReset, washout::Pose::Zero());
  EXPECT_EQ(r.words.back(), W(Command::kDisable));
  EXPECT_EQ(r.base.state(), moog::State::kDisabled);
}

TEST(MoogDriver, ResetRestartsFromIdle) {
  Rig r(FastEngage());
  EngageRig(r);
  r.driver.Reset();
  EXPECT_EQ(r.driver.state(), DriverState::kIdle);
  EXPECT_FALSE(r.driver.has_feedback());
  EXPECT_EQ(r.driver.Step(0, Request::kNone, washout::Pose::Zero(), nullptr).word, 0u);
}

TEST(MoogDriver, APlatformFileWithoutLimitsIsAOneLineError) {
  DriverParams dp;
  dp.limits = config::LoadPlatformConfig(std::string(CYBERCUE_CONFIG_DIR) + "/platform/simona.yaml").limits;
  try {
    MoogDriver d(dp);
    FAIL() << "accepted a platform without envelope";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("envelope"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  dp.limits = MoogLimits();
  dp.limits.has_velocity = false;
  try {
    MoogDriver d(dp);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_max"), std::string::npos) << e.what();
  }
}

TEST(MoogDriver, AResetTheBaseIgnoresFallsBackToFaultAfterFiveSeconds) {
  DriverParams dp;
  dp.limits = MoogLimits();
  MoogDriver d(dp);
  FeedbackRecord fb;
  fb.packet.state_word = moog::kModeDof | static_cast<uint32_t>(moog::State::kIdle);
  int64_t now = 0;
  d.Step(now, Request::kEngage, washout::Pose::Zero(), &fb);
  fb.packet.state_word = moog::kModeDof | static_cast<uint32_t>(moog::State::kFault2);
  fb.packet.fault = moog::kFaultEstop;
  for (int k = 1; k < 5; ++k) {
    now = k * kTickNs;
    fb.arrival_ns = now;
    d.Step(now, k == 3 ? Request::kReset : Request::kNone, washout::Pose::Zero(), &fb);
  }
  ASSERT_EQ(d.state(), DriverState::kResetting);
  int k = 5;
  for (; k < 1000 && d.state() == DriverState::kResetting; ++k) {
    now = k * kTickNs;
    fb.arrival_ns = now;
    d.Step(now, Request::kNone, washout::Pose::Zero(), &fb);
  }
  EXPECT_EQ(d.state(), DriverState::kFault);
  EXPECT_NEAR((k - 1 - 3) * kDt, 5.0, 2 * kDt);
  EXPECT_EQ(d.fault(), DriverFault::kPlatformFault);
}

// The platform file's new sections: range checks beside the keys.
TEST(PlatformLimits, BadEnvelopeOrVelocityIsAOneLineErrorNamingTheKey) {
  const std::string base = Slurp(std::string(CYBERCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml");
  const std::pair<std::pair<std::string, std::string>, std::string> cases[] = {
      {{"roll_deg: [-21.0, 21.0]", "roll_deg: [5.0, 21.0]"}, "key 'envelope.roll_deg': must be [min < 0, max > 0]"},
      {{"  z: 0.3\n", "  z: -0.3\n"}, "key 'velocity_max.z'"},
      {{"  yaw_deg_s: 40.0\n", ""}, "key 'velocity_max.yaw_deg_s'"},
      {{"  x: 0.5\n", "  x: 0.5\n  w: 1\n"}, "key 'velocity_max.w'"},
  };
  for (const auto& [edit, expect] : cases) {
    std::string text = base;
    const size_t at = text.find(edit.first);
    ASSERT_NE(at, std::string::npos) << edit.first;
    text.replace(at, edit.first.size(), edit.second);
    const testing::TempDir dir;  // removed with the file after the case
    const std::string f = dir / "moog-bad.yaml";
    { std::ofstream(f) << text; }
    try {
      config::LoadPlatformConfig(f);
      ADD_FAILURE() << "accepted: " << edit.second;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(f + ":"), std::string::npos) << m;
      EXPECT_NE(m.find(expect), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace cybercue::drivers
