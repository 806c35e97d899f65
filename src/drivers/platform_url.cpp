#include "cybercue/drivers/platform_url.h"

#include <arpa/inet.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "cybercue/config/task_config.h"
#include "cybercue/error.h"

namespace cybercue::drivers {
namespace {

[[noreturn]] void Bad(const std::string& url, const std::string& problem) {
  throw InputError("--platform-out '" + url + "': " + problem);
}

long ParseNumber(const std::string& url, const std::string& what, const std::string& s, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi)
    Bad(url, what + " '" + s + "' is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

void HostPort(const std::string& url, const std::string& hp, bool port_required, PlatformUrl& u) {
  const size_t colon = hp.rfind(':');
  u.addr = hp.substr(0, colon);
  if (colon != std::string::npos)
    u.port = static_cast<uint16_t>(ParseNumber(url, "port", hp.substr(colon + 1), 1, 65535));
  else if (port_required)
    Bad(url, "needs ADDR:PORT");
  in_addr a{};
  if (inet_pton(AF_INET, u.addr.c_str(), &a) != 1) Bad(url, "'" + u.addr + "' is not an IPv4 address");
}

std::string ResolveFormat(const std::string& url, const std::string& f) {
  if (f.empty()) Bad(url, "needs format=FILE (a rig template, e.g. format=rigs/smc3.yaml)");
  if (std::filesystem::exists(f)) return f;
  const std::string shipped = config::DefaultConfigDir() + "/" + f;
  if (std::filesystem::exists(shipped)) return shipped;
  Bad(url, "format file '" + f + "' not found (as given nor in " + config::DefaultConfigDir() + ")");
}

}  // namespace

PlatformUrl ParsePlatformUrl(const std::string& url) {
  PlatformUrl u;
  u.text = url;
  const size_t sep = url.find("://");
  if (sep == std::string::npos) Bad(url, "not a URL (expected moog6dof2000e://, serial:// or udp://)");
  const std::string scheme = url.substr(0, sep);
  std::string rest = url.substr(sep + 3);
  std::string query;
  if (const size_t q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  std::map<std::string, std::string> params;
  for (size_t pos = 0; pos < query.size();) {
    size_t amp = query.find('&', pos);
    if (amp == std::string::npos) amp = query.size();
    const std::string kv = query.substr(pos, amp - pos);
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) Bad(url, "query item '" + kv + "' is not key=value");
    params[kv.substr(0, eq)] = kv.substr(eq + 1);
    pos = amp + 1;
  }
  auto take = [&](const std::string& k) -> std::string {
    auto it = params.find(k);
    if (it == params.end()) return {};
    std::string v = it->second;
    params.erase(it);
    return v;
  };
  if (scheme == "moog6dof2000e") {
    u.kind = PlatformUrl::Kind::kMoog;
    u.port = moog::kBasePort;
    HostPort(url, rest, false, u);
    const std::string h = take("heave");
    if (h == "e11")
      u.heave = moog::Heave::kE11;
    else if (h == "e16")
      u.heave = moog::Heave::kE16;
    else
      Bad(url, h.empty() ? "needs heave=e11 or heave=e16 (the base's firmware: the wrong one is a 0.23 m step)"
                         : "heave '" + h + "' must be e11 or e16");
    if (const std::string b = take("bind"); !b.empty())
      u.bind_port = static_cast<uint16_t>(ParseNumber(url, "bind", b, 0, 65535));
  } else if (scheme == "serial") {
    u.kind = PlatformUrl::Kind::kSerial;
    u.device = rest;
    if (u.device.empty()) Bad(url, "needs a device (serial:///dev/ttyUSB0?format=...)");
    if (const std::string b = take("baud"); !b.empty())
      u.baud = static_cast<int>(ParseNumber(url, "baud", b, 50, 12000000));
    u.format = ResolveFormat(url, take("format"));
  } else if (scheme == "udp") {
    u.kind = PlatformUrl::Kind::kUdp;
    HostPort(url, rest, true, u);
    u.format = ResolveFormat(url, take("format"));
  } else {
    Bad(url, "unknown scheme '" + scheme + "' (expected moog6dof2000e://, serial:// or udp://)");
  }
  if (!params.empty()) Bad(url, "unknown query key '" + params.begin()->first + "'");
  return u;
}

}  // namespace cybercue::drivers
