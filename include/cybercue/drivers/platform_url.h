#pragma once
// Platform output URLs (`--platform-out URL`):
//   moog6dof2000e://ADDR[:PORT]?heave=e11|e16[&bind=PORT]   PORT default 991
//   serial://DEVICE?format=FILE[&baud=N]                   DEVICE e.g. /dev/ttyUSB0
//   udp://ADDR:PORT?format=FILE
// format= is a rig template (rig_template.h), read as given or, if no such
// file exists, from the shipped config directory (e.g. format=rigs/smc3.yaml).
// Errors: InputError "--platform-out '<url>': <problem>" (one line).
#include <cstdint>
#include <string>

#include "cybercue/drivers/moog_codec.h"

namespace cybercue::drivers {

struct PlatformUrl {
  enum class Kind { kMoog, kSerial, kUdp } kind = Kind::kMoog;
  std::string text;  // as given
  std::string addr;  // moog, udp: IPv4 address
  uint16_t port = 0;
  uint16_t bind_port = 0;  // moog: local port (0 = any)
  moog::Heave heave = moog::Heave::kE16;
  std::string device;  // serial
  int baud = 0;        // serial: 0 = the template's
  std::string format;  // serial, udp: template file (resolved)
};

PlatformUrl ParsePlatformUrl(const std::string& url);

}  // namespace cybercue::drivers
