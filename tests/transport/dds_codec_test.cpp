// The Fast DDS codec (src/transport/dds_codec.h): every message with a DDS
// twin, each field holding a value no other field holds (filled_messages.h),
// comes back from its fastddsgen type, and from that type's CDR
// serialization (what goes on the wire), equal to what went in. One test a
// message; checked against the input itself: a field dropped, swapped or narrowed fails.
#include "dds_codec.h"

#include <gtest/gtest.h>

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
