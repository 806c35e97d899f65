#include "cybercue/transport/motion_source.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>

#include "cybercue/error.h"
#include "cybercue/transport/dds_motion.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/units.h"

namespace cybercue::transport {
namespace {

constexpr double kFtToM = 0.3048;  // m per international foot (exact)

uint32_t Be32(const uint8_t* p) noexcept {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
float BeFloat(const uint8_t* p) noexcept {
  const uint32_t u = Be32(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
uint32_t Le32(const uint8_t* p) noexcept {
  return (uint32_t{p[3]} << 24) | (uint32_t{p[2]} << 16) | (uint32_t{p[1]} << 8) | uint32_t{p[0]};
}
float LeFloat(const uint8_t* p) noexcept {
  const uint32_t u = Le32(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

bool Finite(const MotionSample& s) noexcept {
  const double v[] = {s.fx, s.fy, s.fz, s.p, s.q, s.r};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return !s.has_attitude || (std::isfinite(s.phi) && std::isfinite(s.theta) && std::isfinite(s.psi));
}

// A UDP socket bound to ADDR:PORT, decoding each datagram.
class UdpMotionSource final : public MotionSource {
 public:
  enum class Kind { kFgNetFdm, kXPlane };
  UdpMotionSource(const std::string& name, Kind kind, const std::string& addr, int port, int xplane_version)
      : name_(name), kind_(kind), xplane_version_(xplane_version) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw InputError("--motion " + name + ": cannot open a UDP socket: " + std::strerror(errno));
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(static_cast<uint16_t>(port));
    if (::inet_pton(AF_INET, addr.c_str(), &sa.sin_addr) != 1) {
      ::close(fd_);
      throw InputError("--motion " + name + ": '" + addr + "' is not an IPv4 address");
    }
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
      const int e = errno;
      ::close(fd_);
      throw InputError("--motion " + name + ": cannot bind " + addr + ":" + std::to_string(port) + ": " +
                       std::strerror(e));
    }
  }
  ~UdpMotionSource() override { ::close(fd_); }
  const std::string& name() const override { return name_; }
  int Receive(int timeout_ms, MotionSample* out, PacketResult* result, uint32_t* version) override {
    pollfd pfd{fd_, POLLIN, 0};
    const int pr = ::poll(&pfd, 1, timeout_ms);
    if (pr == 0) return 0;
    if (pr < 0) return errno == EINTR ? 0 : -1;
    const ssize_t n = ::recv(fd_, buf_, sizeof buf_, 0);
    if (n < 0) return errno == EINTR || errno == EAGAIN ? 0 : -1;
    *version = 0;
    *result = kind_ == Kind::kFgNetFdm ? DecodeFgNetFdm(buf_, static_cast<size_t>(n), out, version)
                                       : DecodeXPlaneData(buf_, static_cast<size_t>(n), out, xplane_version_);
    return 1;
  }

 private:
  std::string name_;
  Kind kind_;
  int xplane_version_ = 11;
  int fd_ = -1;
  uint8_t buf_[65536];
};

// aircraft_motion_t on the host's LCM bus.
class LcmMotionSource final : public MotionSource {
 public:
  LcmMotionSource(const std::string& name, LcmBus* bus) : name_(name), bus_(bus) {
    if (!bus_) throw InputError("--motion " + name + ": needs the host's LCM bus");
    bus_->SubscribeAircraftMotion([this](const void* data, int size) {
      Pending p;
      AircraftMotionMsg m;
      if (!Decode(data, size, &m)) {
        p.result = PacketResult::kBadSize;
      } else {
        p.result = PacketResult::kOk;
        p.s = ToMotionSample(m);
      }
      pending_.push_back(p);
    });
  }
  const std::string& name() const override { return name_; }
  int Receive(int timeout_ms, MotionSample* out, PacketResult* result, uint32_t* version) override {
    if (pending_.empty()) {
      const int h = bus_->Handle(timeout_ms);
      if (h < 0) return -1;
      if (pending_.empty()) return 0;
    }
    *out = pending_.front().s;
    *result = pending_.front().result;
    *version = 0;
    pending_.pop_front();
    return 1;
  }

 private:
  struct Pending {
    MotionSample s;
    PacketResult result = PacketResult::kOk;
  };
  std::string name_;
  LcmBus* bus_;
  std::deque<Pending> pending_;  // the receiver thread only
};

}  // namespace

MotionSample ToMotionSample(const AircraftMotionMsg& m) noexcept {
  MotionSample s;
  s.seq = m.seq;
  s.t = m.t;
  s.fx = m.f[0], s.fy = m.f[1], s.fz = m.f[2];
  s.p = m.omega[0], s.q = m.omega[1], s.r = m.omega[2];
  s.has_attitude = (m.flags & motion_flags::kAttitude) != 0;
  if (s.has_attitude) s.phi = m.euler[0], s.theta = m.euler[1], s.psi = m.euler[2];
  return s;
}

const char* PacketResultName(PacketResult r) {
  switch (r) {
    case PacketResult::kOk:
      return "ok";
    case PacketResult::kBadVersion:
      return "unknown packet version";
    case PacketResult::kBadSize:
      return "bad packet size";
    case PacketResult::kNotMine:
      return "not a packet of this format";
  }
  return "?";
}

const char* SampleCheckName(SampleCheck c) {
  switch (c) {
    case SampleCheck::kOk:
      return "ok";
    case SampleCheck::kNonFinite:
      return "not finite";
    case SampleCheck::kOutOfRange:
      return "out of physical range";
    case SampleCheck::kOutOfOrder:
      return "out of order";
  }
  return "?";
}

PacketResult DecodeFgNetFdm(const uint8_t* d, size_t n, MotionSample* out, uint32_t* version) noexcept {
  if (n < 8) return PacketResult::kBadSize;
  const uint32_t v = Be32(d);
  if (version) *version = v;
  if (v != kFgNetFdmVersion && v != kFgNetFdmVersion + 1) return PacketResult::kBadVersion;
  if (v == kFgNetFdmVersion ? n != kFgNetFdmSize : n < 112) return PacketResult::kBadSize;
  const double phi = BeFloat(d + 36), theta = BeFloat(d + 40), psi = BeFloat(d + 44);
  const double phid = BeFloat(d + 56), thetad = BeFloat(d + 60), psid = BeFloat(d + 64);
  MotionSample s;
  s.phi = phi, s.theta = theta, s.psi = psi;
  s.has_attitude = true;
  const double sp = std::sin(phi), cp = std::cos(phi), st = std::sin(theta), ct = std::cos(theta);
  s.p = phid - psid * st;
  s.q = thetad * cp + psid * sp * ct;
  s.r = psid * cp * ct - thetad * sp;
  s.fx = static_cast<double>(BeFloat(d + 100)) * kFtToM;
  s.fy = static_cast<double>(BeFloat(d + 104)) * kFtToM;
  s.fz = static_cast<double>(BeFloat(d + 108)) * kFtToM;
  *out = s;
  return PacketResult::kOk;
}

PacketResult DecodeXPlaneData(const uint8_t* d, size_t n, MotionSample* out, int version) noexcept {
  if (n < 5 || std::memcmp(d, "DATA", 4) != 0) return PacketResult::kNotMine;
  if ((n - 5) % kXPlaneRecordSize != 0 || n == 5) return PacketResult::kBadSize;
  bool g = false, w = false, a = false;
  MotionSample s;
  for (size_t off = 5; off + kXPlaneRecordSize <= n; off += kXPlaneRecordSize) {
    const uint32_t idx = Le32(d + off);
    float v[8];
    for (int i = 0; i < 8; ++i) v[i] = LeFloat(d + off + 4 + 4 * static_cast<size_t>(i));
    if (idx == 4) {
      s.fx = kGravity * v[5];
      s.fy = kGravity * v[6];
      s.fz = -kGravity * v[4];
      g = true;
    } else if (idx == 16) {
      if (version >= 12) {
        s.p = v[0] * kDegToRad, s.q = v[1] * kDegToRad, s.r = v[2] * kDegToRad;
      } else {
        s.q = v[0], s.p = v[1], s.r = v[2];
      }
      w = true;
    } else if (idx == 17) {
      s.theta = v[0] * kDegToRad, s.phi = v[1] * kDegToRad, s.psi = v[2] * kDegToRad;
      a = true;
    }
  }
  if (!(g && w && a)) return PacketResult::kNotMine;
  s.has_attitude = true;
  *out = s;
  return PacketResult::kOk;
}

SampleCheck CheckSample(const MotionSample& s, const MotionSample& last) noexcept {
  if (!Finite(s)) return SampleCheck::kNonFinite;
  for (double f : {s.fx, s.fy, s.fz})
    if (std::abs(f) > kMaxSpecificForce) return SampleCheck::kOutOfRange;
  for (double w : {s.p, s.q, s.r})
    if (std::abs(w) > kMaxBodyRate) return SampleCheck::kOutOfRange;
  if (s.has_attitude &&
      (std::abs(s.phi) > 2.0 * kPi || std::abs(s.theta) > 0.5 * kPi + 1e-6 || std::abs(s.psi) > 2.0 * kPi))
    return SampleCheck::kOutOfRange;
  if (s.seq >= 0 && last.seq >= 0 && s.seq <= last.seq) return SampleCheck::kOutOfOrder;
  if (!std::isnan(s.t) && !std::isnan(last.t) && !(s.t > last.t)) return SampleCheck::kOutOfOrder;
  return SampleCheck::kOk;
}

std::unique_ptr<MotionSource> OpenMotionSource(const std::string& source, LcmBus* bus, const DdsMotionOptions& dds) {
  if (source == "lcm") return std::make_unique<LcmMotionSource>(source, bus);
  if (source == "dds") return OpenDdsMotionSource(dds);
  const auto sep = source.find("://");
  if (sep == std::string::npos)
    throw InputError("--motion " + source + ": not a source (fgnetfdm://ADDR:PORT, xplane://ADDR:PORT, lcm, dds)");
  const std::string scheme = source.substr(0, sep);
  std::string rest = source.substr(sep + 3);
  // xplane://ADDR:PORT?version=11|12: the layout of X-Plane's record 16.
  int xplane_version = 11;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    const std::string query = rest.substr(q + 1);
    rest = rest.substr(0, q);
    if (scheme != "xplane")
      throw InputError("--motion " + source + ": '?" + query + "': options only for xplane:// (?version=11|12)");
    if (query == "version=10" || query == "version=11") {
      xplane_version = 11;
    } else if (query == "version=12") {
      xplane_version = 12;
    } else {
      throw InputError("--motion " + source + ": '?" + query + "': expected ?version=11 or ?version=12");
    }
  }
  UdpMotionSource::Kind kind;
  if (scheme == "fgnetfdm") {
    kind = UdpMotionSource::Kind::kFgNetFdm;
  } else if (scheme == "xplane") {
    kind = UdpMotionSource::Kind::kXPlane;
  } else {
    throw InputError("--motion " + source + ": unknown scheme '" + scheme + "' (fgnetfdm, xplane, lcm, dds)");
  }
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= rest.size())
    throw InputError("--motion " + source + ": expected " + scheme + "://ADDR:PORT");
  const std::string addr = rest.substr(0, colon), port_s = rest.substr(colon + 1);
  int port = 0;
  for (char c : port_s) {
    if (c < '0' || c > '9' || port > 65535) throw InputError("--motion " + source + ": bad port '" + port_s + "'");
    port = port * 10 + (c - '0');
  }
  if (port < 1 || port > 65535) throw InputError("--motion " + source + ": port must be in 1..65535");
  return std::make_unique<UdpMotionSource>(source, kind, addr, port, xplane_version);
}

}  // namespace cybercue::transport
