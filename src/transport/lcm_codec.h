#pragma once
// The LCM codec: every conversion between the plain message mirrors
// (transport/messages.h, motion_source.h, platform_feedback.h) and the types
// lcm-gen makes from msg/*.lcm: one field list a message serves both ways
// (field_copy.h). Private to transport: the generated headers live in the
// build folder and are not installed. The byte-level Encode/Decode of
// lcm_bus.h, motion_source.h and platform_feedback.h are defined in
// lcm_codec.cpp on top of these.
//
// Field for field, same names and order as the .lcm files; the only changes
// of value are SessionMsg::text, cut at kSessionTextMax on the way out, and
// PlatformFeedbackMsg's uint32 words, carried bit for bit in int32 fields.
// None of these allocate except for the std::string fields of the session
// and stick info messages.
#include "cybercue/actuator_setpoints_t.hpp"
#include "cybercue/aircraft_motion_t.hpp"
#include "cybercue/loop_timing_t.hpp"
#include "cybercue/platform_feedback_t.hpp"
#include "cybercue/session_t.hpp"
#include "cybercue/simulator_motion_t.hpp"
#include "cybercue/stick_info_t.hpp"
#include "cybercue/stick_t.hpp"
#include "cybercue/tracking_state_t.hpp"
#include "cybercue/transport/messages.h"
#include "cybercue/transport/motion_source.h"
#include "cybercue/transport/platform_feedback.h"

namespace cybercue::transport::lcm_codec {

cybercue::stick_t ToLcm(const StickMsg& m);
void FromLcm(const cybercue::stick_t& o, StickMsg& m);
cybercue::stick_info_t ToLcm(const StickInfoMsg& m);
void FromLcm(const cybercue::stick_info_t& o, StickInfoMsg& m);
cybercue::tracking_state_t ToLcm(const StateMsg& m);
void FromLcm(const cybercue::tracking_state_t& o, StateMsg& m);
cybercue::actuator_setpoints_t ToLcm(const SetpointsMsg& m);
void FromLcm(const cybercue::actuator_setpoints_t& o, SetpointsMsg& m);
cybercue::loop_timing_t ToLcm(const TimingMsg& m);
void FromLcm(const cybercue::loop_timing_t& o, TimingMsg& m);
cybercue::session_t ToLcm(const SessionMsg& m);  // text cut at kSessionTextMax
void FromLcm(const cybercue::session_t& o, SessionMsg& m);
cybercue::aircraft_motion_t ToLcm(const AircraftMotionMsg& m);
void FromLcm(const cybercue::aircraft_motion_t& o, AircraftMotionMsg& m);
cybercue::simulator_motion_t ToLcm(const SimulatorMotionMsg& m);
void FromLcm(const cybercue::simulator_motion_t& o, SimulatorMotionMsg& m);
cybercue::platform_feedback_t ToLcm(const PlatformFeedbackMsg& m);
void FromLcm(const cybercue::platform_feedback_t& o, PlatformFeedbackMsg& m);

}  // namespace cybercue::transport::lcm_codec
