#include "dds_codec.h"

#include <cstddef>

namespace cybercue::transport::dds_codec {

void ToDds(const StickMsg& m, cybercue::msg::Stick& d) {
  d.utime(m.utime);
  d.seq(m.seq);
  d.u(m.u);
  d.publisher_id(m.publisher_id);
  d.session_nonce(m.session_nonce);
  d.flags(m.flags);
}
void FromDds(const cybercue::msg::Stick& d, StickMsg& m) {
  m.utime = d.utime();
  m.seq = d.seq();
  m.u = d.u();
  m.publisher_id = d.publisher_id();
  m.session_nonce = d.session_nonce();
  m.flags = d.flags();
}

void ToDds(const StateMsg& m, cybercue::msg::TrackingState& d) {
  d.utime(m.utime);
  d.seq(m.seq);
  d.t(m.t);
  d.ft(m.ft);
  d.fd(m.fd);
  d.phi(m.phi);
  d.e(m.e);
  d.phi_w(m.phi_w);
  d.u(m.u);
  d.status(m.status);
  d.fault(m.fault);
}
void FromDds(const cybercue::msg::TrackingState& d, StateMsg& m) {
  m.utime = d.utime();
  m.seq = d.seq();
  m.t = d.t();
  m.ft = d.ft();
  m.fd = d.fd();
  m.phi = d.phi();
  m.e = d.e();
  m.phi_w = d.phi_w();
  m.u = d.u();
  m.status = d.status();
  m.fault = d.fault();
}

void ToDds(const SetpointsMsg& m, cybercue::msg::ActuatorSetpoints& d) {
  d.utime(m.utime);
  d.seq(m.seq);
  for (size_t i = 0; i < 6; ++i) {
    d.pose()[i] = m.pose[i];
    d.length()[i] = m.length[i];
  }
  d.status(m.status);
  d.fault(m.fault);
}
void FromDds(const cybercue::msg::ActuatorSetpoints& d, SetpointsMsg& m) {
  m.utime = d.utime();
  m.seq = d.seq();
  for (size_t i = 0; i < 6; ++i) {
    m.pose[i] = d.pose()[i];
    m.length[i] = d.length()[i];
  }
  m.status = d.status();
  m.fault = d.fault();
}

void ToDds(const AircraftMotionMsg& m, cybercue::msg::AircraftMotion& d) {
  d.utime(m.utime);
  d.seq(m.seq);
  d.t(m.t);
  for (size_t i = 0; i < 3; ++i) {
    d.f()[i] = m.f[i];
    d.omega()[i] = m.omega[i];
    d.euler()[i] = m.euler[i];
  }
  d.flags(m.flags);
}
void FromDds(const cybercue::msg::AircraftMotion& d, AircraftMotionMsg& m) {
  m.utime = d.utime();
  m.seq = d.seq();
  m.t = d.t();
  for (size_t i = 0; i < 3; ++i) {
    m.f[i] = d.f()[i];
    m.omega[i] = d.omega()[i];
    m.euler[i] = d.euler()[i];
  }
  m.flags = d.flags();
}

}  // namespace cybercue::transport::dds_codec
