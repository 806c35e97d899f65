// The live-motion decoders on packets built from the formats themselves:
// FGNetFDM v24 from FlightGear's net_fdm.hxx (the struct re-declared here
// field by field, each field swapped to network byte order), X-Plane DATA
// records from the record layout, aircraft_motion_t through LCM's codec; the
// checks on samples; the sources' bad input (scheme, bind).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "cybercue/error.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/motion_source.h"
#include "cybercue/units.h"

namespace cybercue::transport {
namespace {

constexpr double kTolFloat = 1e-6;  // relative: the wire carries float32
constexpr double kFt = 0.3048;

// FlightGear src/Network/net_fdm.hxx, FG_NET_FDM_VERSION 24, transcribed.
struct FGNetFDM24 {
  uint32_t version, padding;
  double longitude, latitude, altitude;
  float agl, phi, theta, psi, alpha, beta;
  float phidot, thetadot, psidot, vcas, climb_rate;
  float v_north, v_east, v_down, v_body_u, v_body_v, v_body_w;
  float A_X_pilot, A_Y_pilot, A_Z_pilot;
  float stall_warning, slip_deg;
  uint32_t num_engines, eng_state[4];
  float rpm[4], fuel_flow[4], fuel_px[4], egt[4], cht[4], mp_osi[4], tit[4], oil_temp[4], oil_px[4];
  uint32_t num_tanks;
  float fuel_quantity[4];
  uint32_t num_wheels, wow[3];
  float gear_pos[3], gear_steer[3], gear_compression[3];
  uint32_t cur_time;
  int32_t warp;
  float visibility;
  float elevator, elevator_trim_tab, left_flap, right_flap, left_aileron, right_aileron, rudder, nose_wheel, speedbrake,
      spoilers;
};
static_assert(sizeof(FGNetFDM24) == 408);

void PutBe(uint8_t* p, const void* v, size_t n) {
  for (size_t i = 0; i < n; ++i) p[i] = static_cast<const uint8_t*>(v)[n - 1 - i];  // little-endian host
}
template <typename T>
void Field(std::vector<uint8_t>& b, const FGNetFDM24& f, const T& member) {
  const size_t off =
      static_cast<size_t>(reinterpret_cast<const uint8_t*>(&member) - reinterpret_cast<const uint8_t*>(&f));
  PutBe(b.data() + off, &member, sizeof member);
}

struct Fdm {
  float phi = 0, theta = 0, psi = 0, phidot = 0, thetadot = 0, psidot = 0, ax = 0, ay = 0, az = 0;
  uint32_t version = 24;
};
std::vector<uint8_t> FdmPacket(const Fdm& in) {
  FGNetFDM24 f{};
  f.version = in.version;
  f.phi = in.phi, f.theta = in.theta, f.psi = in.psi;
  f.phidot = in.phidot, f.thetadot = in.thetadot, f.psidot = in.psidot;
  f.A_X_pilot = in.ax, f.A_Y_pilot = in.ay, f.A_Z_pilot = in.az;
  f.altitude = 1000.0;
  f.vcas = 100.0f;
  std::vector<uint8_t> b(sizeof f, 0);
  Field(b, f, f.version);
  Field(b, f, f.altitude);
  for (const float* m :
       {&f.phi, &f.theta, &f.psi, &f.phidot, &f.thetadot, &f.psidot, &f.vcas, &f.A_X_pilot, &f.A_Y_pilot, &f.A_Z_pilot})
    Field(b, f, *m);
  return b;
}

TEST(FgNetFdm, LevelFlightIsOneGDownAndZeroRates) {
  Fdm f;
  f.az = static_cast<float>(-kGravity / kFt);
  const auto b = FdmPacket(f);
  MotionSample s;
  uint32_t v = 0;
  ASSERT_EQ(DecodeFgNetFdm(b.data(), b.size(), &s, &v), PacketResult::kOk);
  EXPECT_EQ(v, 24u);
  EXPECT_NEAR(s.fz, -kGravity, kGravity * kTolFloat);
  EXPECT_EQ(s.fx, 0.0);
  EXPECT_EQ(s.p, 0.0);
  EXPECT_TRUE(s.has_attitude);
}

// Body rates from Euler rates, checked against the inverse map
// (phidot = p + (q sin phi + r cos phi) tan theta, thetadot = q cos phi - r
// sin phi, psidot = (q sin phi + r cos phi) / cos theta), a second method.
TEST(FgNetFdm, EulerRatesBecomeBodyRates) {
  Fdm f;
  f.phi = 0.4f, f.theta = -0.3f, f.psi = 2.0f;
  f.phidot = 0.05f, f.thetadot = -0.12f, f.psidot = 0.2f;
  f.ax = 3.0f, f.ay = -1.5f, f.az = -33.0f;
  const auto b = FdmPacket(f);
  MotionSample s;
  ASSERT_EQ(DecodeFgNetFdm(b.data(), b.size(), &s, nullptr), PacketResult::kOk);
  const double phi = f.phi, th = f.theta;
  const double phid = s.p + (s.q * std::sin(phi) + s.r * std::cos(phi)) * std::tan(th);
  const double thd = s.q * std::cos(phi) - s.r * std::sin(phi);
  const double psid = (s.q * std::sin(phi) + s.r * std::cos(phi)) / std::cos(th);
  constexpr double kTolRate = 1e-12;  // rad/s: the same doubles both ways
  EXPECT_NEAR(phid, f.phidot, kTolRate);
  EXPECT_NEAR(thd, f.thetadot, kTolRate);
  EXPECT_NEAR(psid, f.psidot, kTolRate);
  EXPECT_DOUBLE_EQ(s.fx, 3.0 * kFt);
  EXPECT_DOUBLE_EQ(s.fy, -1.5 * kFt);
  EXPECT_DOUBLE_EQ(s.fz, -33.0 * kFt);
  EXPECT_FLOAT_EQ(static_cast<float>(s.phi), 0.4f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.theta), -0.3f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.psi), 2.0f);
}

TEST(FgNetFdm, Version25AcceptedOthersRejected) {
  Fdm f;
  f.version = 25;
  auto b = FdmPacket(f);
  MotionSample s;
  uint32_t v = 0;
  EXPECT_EQ(DecodeFgNetFdm(b.data(), b.size(), &s, &v), PacketResult::kOk);
  for (uint32_t bad : {23u, 26u, 0u, 0x18000000u}) {  // the last: version 24 in the wrong byte order
    f.version = bad;
    b = FdmPacket(f);
    EXPECT_EQ(DecodeFgNetFdm(b.data(), b.size(), &s, &v), PacketResult::kBadVersion) << bad;
    EXPECT_EQ(v, bad);
  }
  f.version = 24;
  b = FdmPacket(f);
  EXPECT_EQ(DecodeFgNetFdm(b.data(), b.size() - 1, &s, &v), PacketResult::kBadSize);
  EXPECT_EQ(DecodeFgNetFdm(b.data(), 4, &s, &v), PacketResult::kBadSize);
}

void PutLe(std::vector<uint8_t>& b, uint32_t u) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(u >> (8 * i)));
}
void Record(std::vector<uint8_t>& b, uint32_t index, std::initializer_list<float> v) {
  PutLe(b, index);
  int k = 0;
  for (float x : v) {
    uint32_t u;
    std::memcpy(&u, &x, 4);
    PutLe(b, u);
    ++k;
  }
  for (; k < 8; ++k) {
    const float unused = -999.0f;
    uint32_t u;
    std::memcpy(&u, &unused, 4);
    PutLe(b, u);
  }
}
std::vector<uint8_t> XpHeader() { return {'D', 'A', 'T', 'A', '<'}; }

TEST(XPlaneData, GLoadsRatesAttitude) {
  auto b = XpHeader();
  Record(b, 3, {120, 118, 0, 0, 0, 0, 0, 0});  // speeds: ignored
  Record(b, 4, {0.2f, 0, 500, 0, 1.25f, 0.1f, -0.05f, 0});
  Record(b, 16, {0.02f, -0.3f, 0.07f});
  Record(b, 17, {5.0f, -20.0f, 270.0f, 268.0f});
  MotionSample s;
  ASSERT_EQ(DecodeXPlaneData(b.data(), b.size(), &s), PacketResult::kOk);
  EXPECT_NEAR(s.fz, -1.25 * kGravity, kGravity * kTolFloat);
  EXPECT_NEAR(s.fx, 0.1 * kGravity, kGravity * kTolFloat);
  EXPECT_NEAR(s.fy, -0.05 * kGravity, kGravity * kTolFloat);
  EXPECT_FLOAT_EQ(static_cast<float>(s.q), 0.02f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.p), -0.3f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.r), 0.07f);
  EXPECT_NEAR(s.theta, 5.0 * kDegToRad, 1e-7);
  EXPECT_NEAR(s.phi, -20.0 * kDegToRad, 1e-7);
  EXPECT_NEAR(s.psi, 270.0 * kDegToRad, 1e-6);
}

// X-Plane 12 sends record 16 as P, Q, R in deg/s (X-Plane 10/11: Q, P, R in
// rad/s; as ArduPilot's X-Plane connector reads the two): the same rates,
// written both ways, decode to the same body rates under their own version,
// and the other records are read alike.
TEST(XPlaneData, Version12AngularVelocitiesArePqrInDegreesPerSecond) {
  constexpr double kP = -0.3, kQ = 0.02, kR = 0.07;  // rad/s
  auto b11 = XpHeader(), b12 = XpHeader();
  for (auto* b : {&b11, &b12}) {
    Record(*b, 4, {0.2f, 0, 500, 0, 1.25f, 0.1f, -0.05f, 0});
    Record(*b, 17, {5.0f, -20.0f, 270.0f, 268.0f});
  }
  Record(b11, 16, {static_cast<float>(kQ), static_cast<float>(kP), static_cast<float>(kR)});
  Record(b12, 16,
         {static_cast<float>(kP * kRadToDeg), static_cast<float>(kQ * kRadToDeg), static_cast<float>(kR * kRadToDeg)});
  MotionSample s11, s12, wrong;
  ASSERT_EQ(DecodeXPlaneData(b11.data(), b11.size(), &s11, 11), PacketResult::kOk);
  ASSERT_EQ(DecodeXPlaneData(b12.data(), b12.size(), &s12, 12), PacketResult::kOk);
  constexpr double kTolRate = 1e-7;  // rad/s: float32 of the degrees
  EXPECT_NEAR(s12.p, kP, kTolRate);
  EXPECT_NEAR(s12.q, kQ, kTolRate);
  EXPECT_NEAR(s12.r, kR, kTolRate);
  EXPECT_NEAR(s11.p, s12.p, kTolRate);
  EXPECT_EQ(s11.fx, s12.fx);
  EXPECT_EQ(s11.fz, s12.fz);
  EXPECT_EQ(s11.theta, s12.theta);
  // Read with the wrong version, X-Plane 12's packet is 57 times too fast
  // and swapped: why the version must be stated.
  ASSERT_EQ(DecodeXPlaneData(b12.data(), b12.size(), &wrong, 11), PacketResult::kOk);
  EXPECT_NEAR(wrong.q, kP * kRadToDeg, 1e-5);
}

TEST(MotionSource, XPlaneVersionOption) {
  for (const char* bad : {"xplane://127.0.0.1:5500?version=13", "xplane://127.0.0.1:5500?rate=5",
                          "fgnetfdm://127.0.0.1:5500?version=12"}) {
    try {
      OpenMotionSource(bad, nullptr);
      ADD_FAILURE() << bad << " opened";
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_EQ(w.find('\n'), std::string::npos) << w;
      EXPECT_EQ(w.rfind(std::string("--motion ") + bad + ": ", 0), 0u) << w;
    }
  }
}

TEST(XPlaneData, IncompleteOrMalformedPacketsRejected) {
  MotionSample s;
  auto b = XpHeader();
  Record(b, 4, {0, 0, 0, 0, 1, 0, 0, 0});
  Record(b, 16, {0, 0, 0});
  EXPECT_EQ(DecodeXPlaneData(b.data(), b.size(), &s), PacketResult::kNotMine);  // no attitude
  Record(b, 17, {0, 0, 0, 0});
  EXPECT_EQ(DecodeXPlaneData(b.data(), b.size() - 3, &s), PacketResult::kBadSize);
  const uint8_t rref[] = {'R', 'R', 'E', 'F', 0, 1, 2, 3};
  EXPECT_EQ(DecodeXPlaneData(rref, sizeof rref, &s), PacketResult::kNotMine);
}

TEST(AircraftMotion, LcmRoundTrip) {
  AircraftMotionMsg m;
  m.utime = 1234567;
  m.seq = 42;
  m.t = 3.25;
  m.f[0] = 0.5, m.f[1] = -0.25, m.f[2] = -9.81;
  m.omega[0] = 0.1, m.omega[1] = 0.2, m.omega[2] = -0.3;
  m.euler[0] = 0.01, m.euler[1] = 0.02, m.euler[2] = 1.5;
  m.flags = motion_flags::kAttitude;
  uint8_t buf[512];
  const int n = Encode(m, buf, sizeof buf);
  ASSERT_GT(n, 0);
  AircraftMotionMsg d;
  ASSERT_TRUE(Decode(buf, n, &d));
  EXPECT_EQ(d.seq, 42);
  EXPECT_EQ(d.t, 3.25);
  EXPECT_EQ(d.f[2], -9.81);
  EXPECT_EQ(d.omega[2], -0.3);
  EXPECT_EQ(d.euler[2], 1.5);
  EXPECT_EQ(d.flags, 1);
  EXPECT_FALSE(Decode(buf, n - 1, &d));
}

struct CheckCase {
  const char* name;
  MotionSample s;
  SampleCheck want;
};
void PrintTo(const CheckCase& c, std::ostream* os) { *os << c.name; }
class SampleChecks : public ::testing::TestWithParam<CheckCase> {};
TEST_P(SampleChecks, Classified) {
  MotionSample last;
  last.seq = 10;
  last.t = 1.0;
  EXPECT_EQ(CheckSample(GetParam().s, last), GetParam().want) << GetParam().name;
}
MotionSample S(double fz, double p, int64_t seq, double t) {
  MotionSample s;
  s.fz = fz, s.p = p, s.seq = seq, s.t = t;
  return s;
}
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
INSTANTIATE_TEST_SUITE_P(All, SampleChecks,
                         ::testing::Values(CheckCase{"level", S(-9.8, 0, 11, 1.01), SampleCheck::kOk},
                                           CheckCase{"no seq, no time", S(-9.8, 0, -1, kNan), SampleCheck::kOk},
                                           CheckCase{"nan fz", S(kNan, 0, 11, 1.01), SampleCheck::kNonFinite},
                                           CheckCase{"inf p", S(-9.8, kInf, 11, 1.01), SampleCheck::kNonFinite},
                                           CheckCase{"31 g", S(-31 * 9.80665, 0, 11, 1.01), SampleCheck::kOutOfRange},
                                           CheckCase{"21 rad/s", S(-9.8, 21, 11, 1.01), SampleCheck::kOutOfRange},
                                           CheckCase{"old seq", S(-9.8, 0, 10, 1.01), SampleCheck::kOutOfOrder},
                                           CheckCase{"old time", S(-9.8, 0, 11, 1.0), SampleCheck::kOutOfOrder}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(MotionSource, BadSourcesAreOneLine) {
  for (const char* bad : {"fgnetfdm://127.0.0.1", "fgnetfdm://127.0.0.1:0", "fgnetfdm://127.0.0.1:99999",
                          "fgnetfdm://localhost:5500", "udp://127.0.0.1:5500", "flightgear", "lcm"}) {
    try {
      OpenMotionSource(bad, nullptr);
      ADD_FAILURE() << bad << " opened";
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_EQ(w.find('\n'), std::string::npos) << w;
      EXPECT_NE(w.find(bad), std::string::npos) << w;
    }
  }
}

TEST(MotionSource, PortInUseCannotBind) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  socklen_t len = sizeof sa;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len), 0);
  const std::string src = "fgnetfdm://127.0.0.1:" + std::to_string(ntohs(sa.sin_port));
  try {
    OpenMotionSource(src, nullptr);
    ADD_FAILURE() << "bound a port in use";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind"), std::string::npos) << e.what();
  }
  ::close(fd);
}

// A packet sent over loopback reaches Receive() decoded.
TEST(MotionSource, ReceivesFgNetFdmOverLoopback) {
  const int probe = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(probe, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  socklen_t len = sizeof sa;
  ::getsockname(probe, reinterpret_cast<sockaddr*>(&sa), &len);
  ::close(probe);  // a free port, released for the source to bind
  auto src = OpenMotionSource("fgnetfdm://127.0.0.1:" + std::to_string(ntohs(sa.sin_port)), nullptr);
  Fdm f;
  f.az = -32.0f;
  const auto b = FdmPacket(f);
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_EQ(::sendto(tx, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&sa), sizeof sa),
            static_cast<ssize_t>(b.size()));
  ::close(tx);
  MotionSample s;
  PacketResult r;
  uint32_t v;
  ASSERT_EQ(src->Receive(1000, &s, &r, &v), 1);
  EXPECT_EQ(r, PacketResult::kOk);
  EXPECT_DOUBLE_EQ(s.fz, -32.0 * kFt);
  EXPECT_EQ(src->Receive(10, &s, &r, &v), 0);
}

// --motion lcm: aircraft_motion_t on CYBERCUE_AIRCRAFT_MOTION (memq://, this
// process only) reaches Receive() as sent; an undecodable message is a bad
// packet.
TEST(MotionSource, LcmSourceReceivesAircraftMotion) {
  LcmBus bus("memq://");
  auto src = OpenMotionSource("lcm", &bus);
  AircraftMotionMsg m;
  m.seq = 7;
  m.t = 0.07;
  m.f[0] = 0.25, m.f[2] = -9.7;
  m.omega[1] = 0.125;
  uint8_t buf[512];
  const int n = Encode(m, buf, sizeof buf);
  ASSERT_EQ(bus.PublishRaw(kAircraftMotionChannel, buf, n), 0);
  MotionSample s;
  PacketResult r;
  uint32_t v;
  ASSERT_EQ(src->Receive(100, &s, &r, &v), 1);
  EXPECT_EQ(r, PacketResult::kOk);
  EXPECT_EQ(s.seq, 7);
  EXPECT_EQ(s.t, 0.07);
  EXPECT_EQ(s.fx, 0.25);
  EXPECT_EQ(s.fz, -9.7);
  EXPECT_EQ(s.q, 0.125);
  EXPECT_FALSE(s.has_attitude);
  ASSERT_EQ(bus.PublishRaw(kAircraftMotionChannel, buf, 3), 0);
  ASSERT_EQ(src->Receive(100, &s, &r, &v), 1);
  EXPECT_EQ(r, PacketResult::kBadSize);
}

}  // namespace
}  // namespace cybercue::transport
