// The Fast DDS codec (src/transport/dds_codec.h): every message with a DDS
// twin, each field holding a value no other field holds (filled_messages.h),
// comes back from its fastddsgen type, and from that type's CDR
// serialization (what goes on the wire), equal to what went in. One test a
// message; checked against the input itself and against the .idl field
// names: a field dropped, swapped or narrowed fails.
#include "dds_codec.h"

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "ActuatorSetpointsPubSubTypes.h"
#include "AircraftMotionPubSubTypes.h"
#include "StickPubSubTypes.h"
#include "TrackingStatePubSubTypes.h"
#include "transport/filled_messages.h"

namespace cybercue::transport {
namespace {

using testing::Filled;

// The field the .idl file names as the mirror's field holds the mirror's
// value: what a round trip alone cannot show (a field list that swapped two
// fields would swap them back).
template <typename T>
void Same(const T& wire, const T& mirror, const char* name) {
  EXPECT_EQ(wire, mirror) << name;
}
template <typename T, size_t N>
void Same(const std::array<T, N>& wire, const T (&mirror)[N], const char* name) {
  for (size_t i = 0; i < N; ++i) EXPECT_EQ(wire[i], mirror[i]) << name << "[" << i << "]";
}
#define SAME(field) Same(d.field(), m.field, #field)
void ExpectNamed(const StickMsg& m, const cybercue::msg::Stick& d) {
  SAME(utime), SAME(seq), SAME(u), SAME(publisher_id), SAME(session_nonce), SAME(flags);
}
void ExpectNamed(const StateMsg& m, const cybercue::msg::TrackingState& d) {
  SAME(utime), SAME(seq), SAME(t), SAME(ft), SAME(fd), SAME(phi), SAME(e), SAME(phi_w), SAME(u);
  SAME(status), SAME(fault);
}
void ExpectNamed(const SetpointsMsg& m, const cybercue::msg::ActuatorSetpoints& d) {
  SAME(utime), SAME(seq), SAME(pose), SAME(length), SAME(status), SAME(fault);
}
void ExpectNamed(const AircraftMotionMsg& m, const cybercue::msg::AircraftMotion& d) {
  SAME(utime), SAME(seq), SAME(t), SAME(f), SAME(omega), SAME(euler), SAME(flags);
}
#undef SAME

// Struct -> DDS type: each field where the .idl file names it.
// Struct -> DDS type -> struct, and struct -> DDS type -> CDR payload -> DDS
// type -> struct (the generated PubSubType's serialize and deserialize: the
// bytes a writer sends): both equal to the input.
template <typename PubSub, typename M>
void ExpectRoundTrips() {
  using Dds = typename PubSub::type;
  const M in = Filled<M>();
  ASSERT_NE(in, M{});
  Dds sent;
  dds_codec::ToDds(in, sent);
  ExpectNamed(in, static_cast<const Dds&>(sent));
  M typed;
  dds_codec::FromDds(sent, typed);
  EXPECT_EQ(typed, in) << "through the generated type";

  PubSub ts;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ts.getSerializedSizeProvider(&sent)());
  ASSERT_TRUE(ts.serialize(&sent, &payload));
  Dds got;
  ASSERT_TRUE(ts.deserialize(&payload, &got));
  M out;
  dds_codec::FromDds(got, out);
  EXPECT_EQ(out, in) << "through the CDR payload";
}

TEST(DdsCodec, Stick) { ExpectRoundTrips<cybercue::msg::StickPubSubType, StickMsg>(); }
TEST(DdsCodec, State) { ExpectRoundTrips<cybercue::msg::TrackingStatePubSubType, StateMsg>(); }
TEST(DdsCodec, Setpoints) { ExpectRoundTrips<cybercue::msg::ActuatorSetpointsPubSubType, SetpointsMsg>(); }
TEST(DdsCodec, AircraftMotion) { ExpectRoundTrips<cybercue::msg::AircraftMotionPubSubType, AircraftMotionMsg>(); }

}  // namespace
}  // namespace cybercue::transport
