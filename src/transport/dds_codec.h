#pragma once
// The Fast DDS codec: every conversion between the plain message mirrors
// (transport/messages.h, motion_source.h) and the types fastddsgen makes from
// msg/*.idl (the twins of the .lcm types: same fields, names, order and
// units): one field list a message serves both ways (field_copy.h). Private
// to transport: the generated headers live in the build folder and are not
// installed.
//
// ToDds fills a sample the caller keeps (the writers reuse one per topic), so
// none of these allocate.
#include "ActuatorSetpoints.h"
#include "AircraftMotion.h"
#include "Stick.h"
#include "TrackingState.h"
#include "cybercue/transport/messages.h"
#include "cybercue/transport/motion_source.h"

namespace cybercue::transport::dds_codec {

void ToDds(const StickMsg& m, cybercue::msg::Stick& d);
void FromDds(const cybercue::msg::Stick& d, StickMsg& m);
void ToDds(const StateMsg& m, cybercue::msg::TrackingState& d);
void FromDds(const cybercue::msg::TrackingState& d, StateMsg& m);
void ToDds(const SetpointsMsg& m, cybercue::msg::ActuatorSetpoints& d);
void FromDds(const cybercue::msg::ActuatorSetpoints& d, SetpointsMsg& m);
void ToDds(const AircraftMotionMsg& m, cybercue::msg::AircraftMotion& d);
void FromDds(const cybercue::msg::AircraftMotion& d, AircraftMotionMsg& m);

}  // namespace cybercue::transport::dds_codec
