// cybercue stick: publishes a stick on CYBERCUE_STICK (or, with --dds, on
// rt/cybercue/stick over Fast DDS with DDS Security), from a CSV (t,u in
// degrees, played in real time) or a sine. For tests and labs without stick
// hardware. It says so: every sample carries stick_t FLAG_SYNTHETIC, and (on
// LCM) a stick_info_t with source SYNTHETIC goes out on CYBERCUE_STICK_INFO
// twice a second, so a human session refuses it unless told
// --allow-synthetic-stick (docs/session.md).
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include "command.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/stick/stick_provenance.h"
#include "cybercue/transport/dds_stick.h"
#include "cybercue/transport/lcm_bus.h"

namespace cybercue::app {
namespace {

struct StickOptions {
  std::string file;
  double sine_amp_deg = 0.0;
  double sine_freq_hz = 0.0;
  double rate = 100.0;
  double duration = -1.0;
  double nan_after = -1.0;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  int64_t publisher_id = 0;  // 0: random
  bool dds = false;          // rt/cybercue/stick over Fast DDS with DDS Security instead of LCM
  std::string dds_security;  // folder of scripts/make-dds-security.sh
  std::string dds_identity = "cockpit";
  int dds_domain = 0;
  bool dds_loopback = false;
};

int RunStick(const StickOptions& o) {
  const bool sine = o.sine_freq_hz != 0.0 || o.sine_amp_deg != 0.0;
  if (sine == !o.file.empty()) throw InputError("cybercue stick: give exactly one of --file or --sine-amp/--sine-freq");
  if (!(o.rate > 0.0 && o.rate <= 1000.0))
    throw InputError("--rate " + std::to_string(o.rate) + ": must be in (0, 1000] Hz");
  if (sine && !(std::isfinite(o.sine_amp_deg) && std::isfinite(o.sine_freq_hz) && o.sine_freq_hz >= 0))
    throw InputError("--sine-amp/--sine-freq: must be finite, frequency >= 0");
  io::CsvTable table;
  std::vector<double> tf, uf;
  if (!sine) {
    table = io::ReadCsv(o.file);
    tf = table.Column("t");
    uf = table.Column("u");
    for (size_t i = 1; i < tf.size(); ++i)
      if (!(tf[i] > tf[i - 1]))
        throw InputError(o.file + ":" + std::to_string(table.line_of_row[i]) + ": time is not increasing");
  }
  double duration = o.duration;
  if (duration < 0) duration = sine ? 10.0 : tf.back();
  if (!(duration > 0.0)) throw InputError("--duration: must be > 0 s");
  std::unique_ptr<transport::LcmBus> bus;
  std::unique_ptr<transport::DdsStickWriter> dds;
  if (o.dds) {
    if (o.dds_security.empty())
      throw InputError("--dds: needs --dds-security DIR (made by scripts/make-dds-security.sh, docs/dds-security.md)");
    transport::DdsStickOptions so;
    so.domain = o.dds_domain;
    so.loopback_only = o.dds_loopback;
    so.security = transport::DdsSecurity::FromDir(o.dds_security, o.dds_identity);
    dds = std::make_unique<transport::DdsStickWriter>(so);
  } else {
    if (!o.dds_security.empty()) throw InputError("--dds-security: only with --dds");
    bus = std::make_unique<transport::LcmBus>(o.lcm_url);
  }
  // Who publishes: a random id per process and a nonce per stream (the host
  // locks a run onto the first one it hears), unless given (tests).
  std::random_device rd;
  auto rand64 = [&] { return static_cast<int64_t>((static_cast<uint64_t>(rd()) << 32) ^ rd()) | 1; };
  const int64_t publisher_id = o.publisher_id != 0 ? o.publisher_id : rand64();
  const int64_t nonce = rand64();

  char what[600];
  if (sine)
    std::snprintf(what, sizeof what, "sine %g deg %g Hz", o.sine_amp_deg, o.sine_freq_hz);
  else
    std::snprintf(what, sizeof what, "file %s", o.file.c_str());
  const transport::StickInfoMsg info = stick::SyntheticStickInfo(publisher_id, nonce, what);
  int64_t next_info_ns = 0;

  // Files play sample by sample at their own times; the sine at --rate.
  const int64_t t0 = rt::MonotonicNs();
  int64_t seq = 0;
  size_t i = 0;
  for (;;) {
    double t, u;
    if (sine) {
      t = static_cast<double>(seq) / o.rate;
      u = o.sine_amp_deg * std::sin(2.0 * std::numbers::pi * o.sine_freq_hz * t);
    } else {
      if (i >= tf.size()) break;
      t = tf[i];
      u = uf[i];
      ++i;
    }
    if (t > duration) break;
    if (o.nan_after >= 0.0 && t >= o.nan_after) u = std::numeric_limits<double>::quiet_NaN();
    rt::RtLoop::SleepUntil(t0 + static_cast<int64_t>(std::llround(t * 1e9)));
    transport::StickMsg m;
    m.utime = rt::RealtimeUs();
    m.seq = seq++;
    m.u = u;
    m.publisher_id = publisher_id;
    m.session_nonce = nonce;
    m.flags = transport::stick_flags::kSynthetic;
    if (bus && rt::MonotonicNs() >= next_info_ns) {  // who publishes: twice a second
      transport::StickInfoMsg im = info;
      im.utime = m.utime;
      bus->Publish(im);
      next_info_ns = rt::MonotonicNs() + 500'000'000;
    }
    if (dds) {
      if (!dds->Publish(m)) throw InputError("--dds: Fast DDS write failed");
    } else if (bus->Publish(m) != 0) {
      throw InputError("--lcm-url " + o.lcm_url + ": publish failed");
    }
  }
  std::fprintf(stderr, "cybercue stick: published %lld samples\n", static_cast<long long>(seq));
  return 0;
}

Registrar stick_command{
    "stick", "Publish a stick (CSV t,u in degrees, or a sine) on CYBERCUE_STICK", [](CLI::App& sub) -> Action {
      auto o = std::make_shared<StickOptions>();
      sub.add_option("--file", o->file, "Stick CSV with columns t,u (degrees), played in real time");
      sub.add_option("--sine-amp", o->sine_amp_deg, "Sine amplitude, degrees");
      sub.add_option("--sine-freq", o->sine_freq_hz, "Sine frequency, Hz");
      sub.add_option("--rate", o->rate, "Sine sample rate, Hz, up to 1000 (default 100)");
      sub.add_option("--duration", o->duration, "Seconds to publish (default: the file's length, or 10 s)");
      sub.add_option("--nan-after", o->nan_after, "Send NaN from this time on (fault injection)");
      sub.add_option("--publisher-id", o->publisher_id, "stick_t publisher_id to send (default: random per process)");
      sub.add_option("--lcm-url", o->lcm_url, "LCM provider URL (default udpm://239.255.76.67:7667?ttl=0)");
      sub.add_flag("--dds", o->dds, "Publish rt/cybercue/stick over Fast DDS with DDS Security instead of LCM");
      sub.add_option("--dds-security", o->dds_security,
                     "With --dds: folder with ca_cert.pem, governance.p7s and this identity's files "
                     "(scripts/make-dds-security.sh)");
      sub.add_option("--dds-identity", o->dds_identity,
                     "With --dds: identity name in --dds-security (default cockpit)");
      sub.add_option("--dds-domain", o->dds_domain, "With --dds: DDS domain id (default 0)");
      sub.add_flag("--dds-loopback", o->dds_loopback, "With --dds: restrict DDS to UDPv4 on 127.0.0.1");
      return [o] { return RunStick(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
