// The Moog 6DOF2000E packets against byte arrays built by hand from the
// interface's public facts (32-byte command, 40-byte feedback, big-endian
// u32/f32, the command words, states, mode bits and heave conventions).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "cybercue/drivers/moog_codec.h"

namespace cybercue::drivers::moog {
namespace {

constexpr double kTolExact = 0.0;  // the chosen values are exact in f32
constexpr double kTolHeave = 1e-12;

// Values exact in f32, with their IEEE-754 bit patterns written out by hand.
//   0.5 = 3F000000, -0.25 = BE800000, 1.0 = 3F800000, 2.0 = 40000000,
//   -1.0 = BF800000, 0.125 = 3E000000
const uint8_t kNewPosition[32] = {
    0x00, 0x00, 0x00, 0x82,  // 130 NEW_POSITION
    0x3F, 0x00, 0x00, 0x00,  // roll 0.5
    0xBE, 0x80, 0x00, 0x00,  // pitch -0.25
    0x3F, 0x80, 0x00, 0x00,  // heave 1.0
    0x40, 0x00, 0x00, 0x00,  // surge 2.0
    0xBF, 0x80, 0x00, 0x00,  // yaw -1.0
    0x3E, 0x00, 0x00, 0x00,  // lateral 0.125
    0x00, 0x00, 0x00, 0x00,  // spare
};

TEST(MoogCodec, CommandBytesAreBigEndianInTheDocumentedOrder) {
  CommandPacket c;
  c.word = 130;
  c.dof = {0.5, -0.25, 1.0, 2.0, -1.0, 0.125};
  uint8_t out[kCommandBytes];
  std::memset(out, 0xEE, sizeof out);
  EncodeCommand(c, out);
  EXPECT_EQ(0, std::memcmp(out, kNewPosition, 32));
  CommandPacket back;
  ASSERT_TRUE(DecodeCommand(kNewPosition, 32, back));
  EXPECT_EQ(back.word, 130u);
  EXPECT_NEAR(back.dof.roll, 0.5, kTolExact);
  EXPECT_NEAR(back.dof.pitch, -0.25, kTolExact);
  EXPECT_NEAR(back.dof.heave, 1.0, kTolExact);
  EXPECT_NEAR(back.dof.surge, 2.0, kTolExact);
  EXPECT_NEAR(back.dof.yaw, -1.0, kTolExact);
  EXPECT_NEAR(back.dof.lateral, 0.125, kTolExact);
  EXPECT_FALSE(DecodeCommand(kNewPosition, 31, back));
  EXPECT_FALSE(DecodeCommand(kNewPosition, 33, back));
}

TEST(MoogCodec, FeedbackBytesDecodeFaultIoStateAndPose) {
  const uint8_t fb[40] = {
      0x00, 0x00, 0x82, 0x02,  // fault: ESTOP | CMD_RANGE_ERR | ENVELOPE
      0x12, 0x34, 0x56, 0x78,  // discrete IO
      0x00, 0x00, 0x00, 0x29,  // state word: DOF mode (0x20) | FAULT_2 (9)
      0x3F, 0x00, 0x00, 0x00, 0xBE, 0x80, 0x00, 0x00, 0x3F, 0x80, 0x00, 0x00, 0x40, 0x00,
      0x00, 0x00, 0xBF, 0x80, 0x00, 0x00, 0x3E, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // spare
  };
  FeedbackPacket f;
  ASSERT_TRUE(DecodeFeedback(fb, 40, f));
  EXPECT_EQ(f.fault, kFaultEstop | kFaultCmdRange | kFaultEnvelope);
  EXPECT_EQ(f.io, 0x12345678u);
  EXPECT_EQ(f.state(), State::kFault2);
  EXPECT_EQ(f.mode(), kModeDof);
  EXPECT_TRUE(IsFault(f.state()));
  EXPECT_NEAR(f.dof.roll, 0.5, kTolExact);
  EXPECT_NEAR(f.dof.lateral, 0.125, kTolExact);
  uint8_t again[kFeedbackBytes];
  EncodeFeedback(f, again);
  EXPECT_EQ(0, std::memcmp(again, fb, 40));
  EXPECT_FALSE(DecodeFeedback(fb, 32, f));
}

struct WordCase {
  Command c;
  uint32_t value;
  const char* name;
};
void PrintTo(const WordCase& w, std::ostream* os) { *os << w.name; }
class MoogWords : public ::testing::TestWithParam<WordCase> {};
TEST_P(MoogWords, HaveTheInterfacesNumbers) {
  EXPECT_EQ(static_cast<uint32_t>(GetParam().c), GetParam().value);
  EXPECT_STREQ(CommandName(GetParam().value), GetParam().name);
}
INSTANTIATE_TEST_SUITE_P(
    All, MoogWords,
    ::testing::Values(WordCase{Command::kDisable, 220, "DISABLE"}, WordCase{Command::kPark, 210, "PARK"},
                      WordCase{Command::kEngage, 180, "ENGAGE"}, WordCase{Command::kStart, 175, "START"},
                      WordCase{Command::kDofMode, 170, "DOF_MODE"}, WordCase{Command::kReset, 160, "RESET"},
                      WordCase{Command::kInhibit, 150, "INHIBIT"},
                      WordCase{Command::kNewPosition, 130, "NEW_POSITION"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MoogCodec, StatesAreTheLowNibble) {
  const std::pair<uint32_t, const char*> states[] = {
      {0, "POWER_UP"}, {1, "IDLE"},    {2, "STANDBY"},  {3, "ENGAGED"},   {7, "PARKING"},
      {8, "FAULT_1"},  {9, "FAULT_2"}, {10, "FAULT_3"}, {11, "DISABLED"}, {12, "INHIBITED"}};
  for (const auto& [v, name] : states) {
    FeedbackPacket f;
    f.state_word = 0x20 | v | 0x100;  // mode and unrelated high bits do not change the state
    EXPECT_STREQ(StateName(static_cast<uint32_t>(f.state())), name) << v;
  }
  EXPECT_EQ(kFaultEstop, 0x8000u);
  EXPECT_EQ(kFaultCmdRange, 0x0200u);
  EXPECT_EQ(kFaultWatchdog, 0x0080u);
  EXPECT_EQ(kFaultComm, 0x0008u);
  EXPECT_EQ(kFaultEnvelope, 0x0002u);
  EXPECT_EQ(kBasePort, 991);
}

// E11: 0 at settled, neutral at -0.2286 m; E16: 0 at neutral; heave positive
// down like cybercue's z. The same physical pose gives heave values 0.2286 m
// apart, and each decodes back to the same pose.
TEST(MoogCodec, E11AndE16GiveTheSamePhysicalPose) {
  washout::Pose neutral = washout::Pose::Zero();
  EXPECT_NEAR(DofFromPose(neutral, Heave::kE11).heave, -0.2286, kTolHeave);
  EXPECT_NEAR(DofFromPose(neutral, Heave::kE16).heave, 0.0, kTolHeave);
  washout::Pose settled = washout::Pose::Zero();
  settled[washout::kZ] = 0.2286;  // settled: 0.2286 m below neutral (z down)
  EXPECT_NEAR(DofFromPose(settled, Heave::kE11).heave, 0.0, kTolHeave);
  washout::Pose q;
  q << 0.1, -0.05, 0.12, 0.2, -0.1, 0.3;
  const Dof e11 = DofFromPose(q, Heave::kE11), e16 = DofFromPose(q, Heave::kE16);
  EXPECT_NEAR(e16.heave - e11.heave, 0.2286, kTolHeave);
  EXPECT_EQ(e11.roll, e16.roll);
  EXPECT_EQ(e11.surge, 0.1);
  EXPECT_EQ(e11.lateral, -0.05);
  EXPECT_EQ(e11.yaw, 0.3);
  const washout::Pose b11 = PoseFromDof(e11, Heave::kE11), b16 = PoseFromDof(e16, Heave::kE16);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(b11[i], q[i], kTolHeave);
    EXPECT_NEAR(b16[i], q[i], kTolHeave);
  }
  // Decoding E11 bytes as E16 is the 0.23 m step the URL's heave= prevents.
  EXPECT_NEAR(PoseFromDof(e11, Heave::kE16)[washout::kZ] - q[washout::kZ], -0.2286, kTolHeave);
}

}  // namespace
}  // namespace cybercue::drivers::moog
