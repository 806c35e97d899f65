#include "cybercue/transport/host_log.h"

#include <cmath>

#include <lcm/lcm-cpp.hpp>

#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"

namespace cybercue::transport {

io::RunData ReadHostLog(const std::string& path) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path + ": cannot open LCM log");
  io::RunData d;
  d.name = path;
  int64_t expect_seq = -1;
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev; ev = log.readNextEvent()) {
    if (ev->channel != kStateChannel) continue;
    StateMsg m;
    if (!Decode(ev->data, ev->datalen, m))
      throw InputError(path + ": event " + std::to_string(ev->eventnum) +
                       ": CYBERCUE_STATE message does not decode as tracking_state_t");
    if (expect_seq >= 0 && m.seq != expect_seq)
      throw InputError(path + ": event " + std::to_string(ev->eventnum) + ": seq " + std::to_string(m.seq) + " after " +
                       std::to_string(expect_seq - 1) + " (messages missing from the log)");
    expect_seq = m.seq + 1;
    for (double v : {m.t, m.ft, m.fd, m.phi, m.e, m.phi_w, m.u})
      if (!std::isfinite(v)) throw InputError(path + ": event " + std::to_string(ev->eventnum) + ": non-finite value");
    AppendToRecord(m, d);
  }
  if (d.t.empty()) throw InputError(path + ": no CYBERCUE_STATE messages in the log");
  return d;
}

}  // namespace cybercue::transport
