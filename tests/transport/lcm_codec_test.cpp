// The LCM codec (src/transport/lcm_codec.h): every message mirror, with each
// field holding a value no other field holds (filled_messages.h), comes back
// from its lcm-gen type, and from that type's encoded bytes, equal to what
// went in. Where transport has a public Encode/Decode for the message, its
// bytes are those of the generated type's encode(). One test a message;
// checked against the input itself and against the .lcm field names: a field
// dropped, swapped or narrowed fails.
#include "lcm_codec.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cybercue/transport/lcm_bus.h"
#include "transport/filled_messages.h"

namespace cybercue::transport {
namespace {

using testing::Filled;

// The generated type's encode() and decode(), through the codec.
template <typename M>
std::vector<uint8_t> WireBytes(const M& m) {
  const auto l = lcm_codec::ToLcm(m);
  std::vector<uint8_t> b(static_cast<size_t>(l.getEncodedSize()));
  EXPECT_EQ(l.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}
template <typename M>
M FromWire(const std::vector<uint8_t>& b) {
  decltype(lcm_codec::ToLcm(M{})) l;
  EXPECT_EQ(l.decode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  M m;
  lcm_codec::FromLcm(l, m);
  return m;
}

// The field of the generated type that the .lcm file names as the mirror's
// field holds the mirror's value: what a round trip alone cannot show (a
// field list that swapped two fields would swap them back).
template <typename T>
void Same(const T& wire, const T& mirror, const char* name) {
  EXPECT_EQ(wire, mirror) << name;
}
template <typename T, size_t N>
void Same(const T (&wire)[N], const T (&mirror)[N], const char* name) {
  for (size_t i = 0; i < N; ++i) EXPECT_EQ(wire[i], mirror[i]) << name << "[" << i << "]";
}
void Same(int32_t wire, uint32_t mirror, const char* name) { EXPECT_EQ(static_cast<uint32_t>(wire), mirror) << name; }
#define SAME(field) Same(o.field, m.field, #field)
void ExpectNamed(const StickMsg& m, const cybercue::stick_t& o) {
  SAME(utime), SAME(seq), SAME(u), SAME(publisher_id), SAME(session_nonce), SAME(flags);
}
void ExpectNamed(const StickInfoMsg& m, const cybercue::stick_info_t& o) {
  SAME(utime), SAME(publisher_id), SAME(session_nonce), SAME(source), SAME(flags), SAME(publisher);
  SAME(device_name), SAME(device_guid), SAME(profile_file), SAME(profile_hash);
}
void ExpectNamed(const StateMsg& m, const cybercue::tracking_state_t& o) {
  SAME(utime), SAME(seq), SAME(t), SAME(ft), SAME(fd), SAME(phi), SAME(e), SAME(phi_w), SAME(u);
  SAME(status), SAME(fault);
}
void ExpectNamed(const SetpointsMsg& m, const cybercue::actuator_setpoints_t& o) {
  SAME(utime), SAME(seq), SAME(pose), SAME(length), SAME(status), SAME(fault);
}
void ExpectNamed(const TimingMsg& m, const cybercue::loop_timing_t& o) {
  SAME(utime), SAME(ticks), SAME(overruns), SAME(wake_latency_p50_us), SAME(wake_latency_p99_us);
  SAME(wake_latency_max_us), SAME(step_time_p99_us);
}
void ExpectNamed(const SessionMsg& m, const cybercue::session_t& o) {
  SAME(utime), SAME(seq), SAME(phase), SAME(subject), SAME(condition), SAME(kind), SAME(run), SAME(runs);
  SAME(countdown_s), SAME(score), SAME(text), SAME(session_id), SAME(flags);
}
void ExpectNamed(const AircraftMotionMsg& m, const cybercue::aircraft_motion_t& o) {
  SAME(utime), SAME(seq), SAME(t), SAME(f), SAME(omega), SAME(euler), SAME(flags);
}
void ExpectNamed(const SimulatorMotionMsg& m, const cybercue::simulator_motion_t& o) {
  SAME(utime), SAME(seq), SAME(t), SAME(f), SAME(omega);
}
void ExpectNamed(const PlatformFeedbackMsg& m, const cybercue::platform_feedback_t& o) {
  SAME(utime), SAME(seq), SAME(arrival_utime), SAME(output), SAME(state), SAME(state_word), SAME(fault_word);
  SAME(io_word), SAME(pose), SAME(dof), SAME(driver_state), SAME(driver_fault);
}
#undef SAME

// Struct -> generated type: each field where the .lcm file names it.
// Struct -> generated type -> struct, and struct -> generated type -> bytes
// -> generated type -> struct: both equal to the input. Where transport
// declares Encode/Decode for the message (lcm_bus.h, motion_source.h,
// platform_feedback.h), Encode writes exactly those bytes, refuses a buffer
// one byte short, and Decode reads them back.
template <typename M>
void ExpectRoundTrips() {
  const M in = Filled<M>();
  ASSERT_NE(in, M{});
  ExpectNamed(in, lcm_codec::ToLcm(in));
  M typed;
  lcm_codec::FromLcm(lcm_codec::ToLcm(in), typed);
  EXPECT_EQ(typed, in) << "through the generated type";
  const std::vector<uint8_t> wire = WireBytes(in);
  EXPECT_EQ(FromWire<M>(wire), in) << "through the encoded bytes";

  uint8_t buf[kMaxEncoded];
  if constexpr (requires { Encode(in, buf, 1); }) {
    const int n = Encode(in, buf, sizeof buf);
    ASSERT_GT(n, 0);
    EXPECT_EQ(std::vector<uint8_t>(buf, buf + n), wire);
    EXPECT_EQ(Encode(in, buf, n - 1), -1) << "a buffer one byte short";
  }
  M out;
  if constexpr (requires { Decode(buf, 1, &out); }) {
    ASSERT_TRUE(Decode(wire.data(), static_cast<int>(wire.size()), &out));
  } else {
    ASSERT_TRUE(Decode(wire.data(), static_cast<int>(wire.size()), out));
  }
  EXPECT_EQ(out, in) << "through Decode";
}

TEST(LcmCodec, Stick) { ExpectRoundTrips<StickMsg>(); }
TEST(LcmCodec, StickInfo) { ExpectRoundTrips<StickInfoMsg>(); }
TEST(LcmCodec, State) { ExpectRoundTrips<StateMsg>(); }
TEST(LcmCodec, Setpoints) { ExpectRoundTrips<SetpointsMsg>(); }
TEST(LcmCodec, Timing) { ExpectRoundTrips<TimingMsg>(); }
TEST(LcmCodec, Session) { ExpectRoundTrips<SessionMsg>(); }
TEST(LcmCodec, AircraftMotion) { ExpectRoundTrips<AircraftMotionMsg>(); }
TEST(LcmCodec, SimulatorMotion) { ExpectRoundTrips<SimulatorMotionMsg>(); }
TEST(LcmCodec, PlatformFeedback) { ExpectRoundTrips<PlatformFeedbackMsg>(); }

// "No score yet" is a NaN on the wire: it arrives as the same NaN.
TEST(LcmCodecSession, NanScoreArrivesBitForBit) {
  SessionMsg in = Filled<SessionMsg>();
  in.score = std::nan("");
  const SessionMsg out = FromWire<SessionMsg>(WireBytes(in));
  EXPECT_EQ(std::bit_cast<uint64_t>(out.score), std::bit_cast<uint64_t>(in.score));
}

// The session's text goes out cut at kSessionTextMax bytes.
TEST(LcmCodecSession, TextIsCutAtTheWireLimit) {
  SessionMsg in = Filled<SessionMsg>();
  in.text = std::string(kSessionTextMax, 'a') + "tail";
  const SessionMsg out = FromWire<SessionMsg>(WireBytes(in));
  EXPECT_EQ(out.text, std::string(kSessionTextMax, 'a'));
  in.text = out.text;
  EXPECT_EQ(out, in);
}

// The uint32 words of the platform feedback travel bit for bit in int32.
TEST(LcmCodecPlatformFeedback, WordsKeepTheirHighBit) {
  const PlatformFeedbackMsg in = Filled<PlatformFeedbackMsg>();
  const auto l = lcm_codec::ToLcm(in);
  EXPECT_LT(l.state_word, 0);
  EXPECT_EQ(static_cast<uint32_t>(l.state_word), in.state_word);
  EXPECT_EQ(static_cast<uint32_t>(l.io_word), in.io_word);
}

}  // namespace
}  // namespace cybercue::transport
