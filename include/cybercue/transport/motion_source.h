#pragma once
// Live aircraft motion into the host (`cybercue host --motion SOURCE`):
// the packet decoders, the checks every sample passes, and the sources a
// receiver thread reads. Nothing here runs in the tick: the receiver decodes
// and checks, then hands a MotionSample to the tick through a seqlock
// (rt/latest_sample.h).
//
// Sources (docs/cueing.md, "Live motion into the host"):
//   fgnetfdm://ADDR:PORT  FlightGear's native FDM packet (FGNetFDM) over UDP,
//                         version 24 (408 bytes, network byte order); version
//                         25 accepted (its leading fields as version 24's).
//                         JSBSim sends it with <output type="FLIGHTGEAR">.
//   xplane://ADDR:PORT[?version=11|12]  X-Plane's UDP "DATA" records 4
//                         (g-loads), 16 (angular velocities) and 17
//                         (attitude); version 12's record 16 differs.
//   lcm                   aircraft_motion_t on CYBERCUE_AIRCRAFT_MOTION
//                         (msg/aircraft_motion_t.lcm) on the host's LCM bus.
//   dds                   its twin AircraftMotion (msg/AircraftMotion.idl) on
//                         rt/cybercue/aircraft_motion over Fast DDS
//                         (transport/dds_motion.h).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace cybercue::transport {

class LcmBus;

inline constexpr const char* kAircraftMotionChannel = "CYBERCUE_AIRCRAFT_MOTION";  // flight model -> host
inline constexpr const char* kMotionChannel = "CYBERCUE_MOTION";         // host log: the motion as the chain used it
inline constexpr const char* kMotionSimChannel = "CYBERCUE_MOTION_SIM";  // host log: what the simulator pilot feels

// aircraft_motion_t.flags
namespace motion_flags {
inline constexpr int32_t kAttitude = 1;
}

// One aircraft motion sample. Body axes x forward, y right, z down, at the
// pilot's eye (the point the source reports).
struct MotionSample {
  int64_t seq = -1;                                     // the source's sequence number (-1: the source has none)
  double t = std::numeric_limits<double>::quiet_NaN();  // s, source simulation time (NaN: none)
  double fx = 0.0, fy = 0.0, fz = 0.0;                  // m/s^2, specific force, TOTAL convention (fz ~ -g level)
  double p = 0.0, q = 0.0, r = 0.0;                     // rad/s, body rates
  double phi = 0.0, theta = 0.0, psi = 0.0;             // rad, valid when has_attitude
  bool has_attitude = false;
};

// The aircraft_motion_t message (msg/aircraft_motion_t.lcm), plain.
struct AircraftMotionMsg {
  int64_t utime = 0, seq = 0;
  double t = 0.0;
  double f[3] = {0.0, 0.0, 0.0};      // m/s^2, total
  double omega[3] = {0.0, 0.0, 0.0};  // rad/s
  double euler[3] = {0.0, 0.0, 0.0};  // rad
  int32_t flags = 0;
  bool operator==(const AircraftMotionMsg&) const = default;
};
int Encode(const AircraftMotionMsg& m, void* buf, int max);
bool Decode(const void* data, int size, AircraftMotionMsg* out);
// The sample an aircraft_motion_t carries (the lcm and dds sources): seq, t,
// f, omega, and euler only when flags has kAttitude.
MotionSample ToMotionSample(const AircraftMotionMsg& m) noexcept;

// The simulator_motion_t message (msg/simulator_motion_t.lcm), plain: the
// simulator pilot's cue of one run tick.
struct SimulatorMotionMsg {
  int64_t utime = 0, seq = 0;
  double t = 0.0;
  double f[3] = {0.0, 0.0, 0.0};      // m/s^2, cabin axes, minus level 1 g
  double omega[3] = {0.0, 0.0, 0.0};  // rad/s
  bool operator==(const SimulatorMotionMsg&) const = default;
};
int Encode(const SimulatorMotionMsg& m, void* buf, int max);
bool Decode(const void* data, int size, SimulatorMotionMsg* out);

enum class PacketResult {
  kOk,          // *out holds the sample
  kBadVersion,  // an FGNetFDM packet of an unknown version (*version holds it)
  kBadSize,     // shorter than the format, or a ragged record
  kNotMine,     // not this format at all (bad header, or a DATA packet missing a record)
};
const char* PacketResultName(PacketResult r);

// FGNetFDM, FlightGear src/Network/net_fdm.hxx, version 24, all fields in
// network byte order: uint32 version, uint32 padding, double longitude,
// latitude, altitude, then floats agl (32), phi (36), theta (40), psi (44),
// alpha, beta, phidot (56), thetadot (60), psidot (64), vcas, climb_rate,
// v_north, v_east, v_down, v_body_u, v_body_v, v_body_w, A_X_pilot (100),
// A_Y_pilot (104), A_Z_pilot (108), ... 408 bytes in all. The rates are
// Euler-angle rates (rad/s); the body rates are
//   p = phidot - psidot sin(theta)
//   q = thetadot cos(phi) + psidot sin(phi) cos(theta)
//   r = psidot cos(phi) cos(theta) - thetadot sin(phi);
// A_*_pilot is the specific force at the pilot's eye in ft/s^2 (total, as an
// accelerometer reads), converted to m/s^2 (x 0.3048). No seq or time.
inline constexpr size_t kFgNetFdmSize = 408;
inline constexpr uint32_t kFgNetFdmVersion = 24;
PacketResult DecodeFgNetFdm(const uint8_t* data, size_t n, MotionSample* out, uint32_t* version) noexcept;

// X-Plane "DATA" packet: "DATA" + one byte, then records of 36 bytes, each a
// little-endian int32 index and 8 little-endian floats (-999 = unused).
//   index 4  "Mach, VVI, g-load": [4] g normal, [5] g axial, [6] g side
//   index 16 "angular velocities": X-Plane 10/11 [0] Q, [1] P, [2] R, rad/s;
//            X-Plane 12 [0] P, [1] Q, [2] R, deg/s (`version` 12)
//   index 17 "pitch, roll, headings": [0] pitch, [1] roll, [2] true heading, deg
// All three records must be in the packet. Specific force (total, m/s^2):
//   fx = g * g_axial, fy = g * g_side, fz = -g * g_normal
// (g normal is +1 in level flight; g axial and g side taken positive
// forward/right, as an accelerometer reads them: docs/cueing.md says which of
// this is confirmed and which assumed).
inline constexpr size_t kXPlaneRecordSize = 36;
PacketResult DecodeXPlaneData(const uint8_t* data, size_t n, MotionSample* out, int version = 11) noexcept;

// The checks a decoded sample passes before the tick may use it.
enum class SampleCheck { kOk, kNonFinite, kOutOfRange, kOutOfOrder };
const char* SampleCheckName(SampleCheck c);
inline constexpr double kMaxSpecificForce = 30.0 * 9.80665;  // m/s^2 per axis (30 g)
inline constexpr double kMaxBodyRate = 20.0;                 // rad/s per axis
// Out of order: seq (when both have one) or t (when both have one) not
// larger than the last accepted sample's. `last` is the last accepted sample
// (seq -1 and t NaN before the first).
SampleCheck CheckSample(const MotionSample& s, const MotionSample& last) noexcept;

// A live source, read by the host's receiver thread.
struct MotionCounts {
  int64_t packets = 0;   // datagrams / messages received
  int64_t accepted = 0;  // samples handed to the tick
  int64_t bad_version = 0, bad_size = 0, not_mine = 0;
  int64_t nonfinite = 0, out_of_range = 0, out_of_order = 0;
  uint32_t last_bad_version = 0;
  int64_t rejected() const { return nonfinite + out_of_range + out_of_order; }
};

class MotionSource {
 public:
  virtual ~MotionSource() = default;
  // The source as the user named it ("fgnetfdm://127.0.0.1:5500").
  virtual const std::string& name() const = 0;
  // Receiver thread: waits up to timeout_ms for one packet. Returns 1 and
  // sets *out when a packet arrived (*result says whether it decoded), 0 on a
  // timeout, < 0 on an error of the source itself.
  virtual int Receive(int timeout_ms, MotionSample* out, PacketResult* result, uint32_t* version) = 0;
};

// Where `--motion dds` reads (the host's --dds-domain and --dds-loopback).
struct DdsMotionOptions {
  int domain = 0;              // 0..232
  bool loopback_only = false;  // UDPv4 on 127.0.0.1 only (tests)
};

// Opens (binds) SOURCE: fgnetfdm://ADDR:PORT, xplane://ADDR:PORT, lcm (on
// `bus`) or dds (a Fast DDS reader with `dds`'s domain and transport).
// Throws InputError "--motion SOURCE: ..." for an unknown scheme, a bad
// address or port, a socket that cannot bind, or a DDS participant that
// cannot be created.
std::unique_ptr<MotionSource> OpenMotionSource(const std::string& source, LcmBus* bus,
                                               const DdsMotionOptions& dds = {});

}  // namespace cybercue::transport
