#include "dds_codec.h"

#include "field_copy.h"

namespace cybercue::transport::dds_codec {
namespace {

using field_copy::Is;
using field_copy::kIn;
using field_copy::kOut;

// Each message's field list, written once for both directions: f(mirror
// field, DDS field), in the order of the .idl file. The generated accessors
// return a reference on a sample being filled and a value (or a const
// reference) on one being read.
void Fields(Is<StickMsg> auto& m, Is<cybercue::msg::Stick> auto& d, auto f) {
  f(m.utime, d.utime()), f(m.seq, d.seq()), f(m.u, d.u()), f(m.publisher_id, d.publisher_id());
  f(m.session_nonce, d.session_nonce()), f(m.flags, d.flags());
}
void Fields(Is<StateMsg> auto& m, Is<cybercue::msg::TrackingState> auto& d, auto f) {
  f(m.utime, d.utime()), f(m.seq, d.seq()), f(m.t, d.t()), f(m.ft, d.ft()), f(m.fd, d.fd()), f(m.phi, d.phi());
  f(m.e, d.e()), f(m.phi_w, d.phi_w()), f(m.u, d.u()), f(m.status, d.status()), f(m.fault, d.fault());
}
void Fields(Is<SetpointsMsg> auto& m, Is<cybercue::msg::ActuatorSetpoints> auto& d, auto f) {
  f(m.utime, d.utime()), f(m.seq, d.seq()), f(m.pose, d.pose()), f(m.length, d.length());
  f(m.status, d.status()), f(m.fault, d.fault());
}
void Fields(Is<AircraftMotionMsg> auto& m, Is<cybercue::msg::AircraftMotion> auto& d, auto f) {
  f(m.utime, d.utime()), f(m.seq, d.seq()), f(m.t, d.t()), f(m.f, d.f()), f(m.omega, d.omega());
  f(m.euler, d.euler()), f(m.flags, d.flags());
}

}  // namespace

void ToDds(const StickMsg& m, cybercue::msg::Stick& d) { Fields(m, d, kOut); }
void FromDds(const cybercue::msg::Stick& d, StickMsg& m) { Fields(m, d, kIn); }
void ToDds(const StateMsg& m, cybercue::msg::TrackingState& d) { Fields(m, d, kOut); }
void FromDds(const cybercue::msg::TrackingState& d, StateMsg& m) { Fields(m, d, kIn); }
void ToDds(const SetpointsMsg& m, cybercue::msg::ActuatorSetpoints& d) { Fields(m, d, kOut); }
void FromDds(const cybercue::msg::ActuatorSetpoints& d, SetpointsMsg& m) { Fields(m, d, kIn); }
void ToDds(const AircraftMotionMsg& m, cybercue::msg::AircraftMotion& d) { Fields(m, d, kOut); }
void FromDds(const cybercue::msg::AircraftMotion& d, AircraftMotionMsg& m) { Fields(m, d, kIn); }

}  // namespace cybercue::transport::dds_codec
