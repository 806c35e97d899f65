#include "cybercue/transport/host_log.h"

#include <cmath>
#include <numbers>

#include <lcm/lcm-cpp.hpp>

#include "cybercue/tracking_state_t.hpp"
#include "cybercue/units.h"

namespace cybercue::transport {

io::RunData ReadHostLog(const std::string& path) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path + ": cannot open LCM log");
  io::RunData d;
  d.file = path;
  int64_t expect_seq = -1;
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev; ev = log.readNextEvent()) {
    if (ev->channel != "CYBERCUE_STATE") continue;
    cybercue::tracking_state_t m;
    if (m.decode(ev->data, 0, ev->datalen) < 0)
      throw InputError(path + ": event " + std::to_string(ev->eventnum) +
                       ": CYBERCUE_STATE message does not decode as tracking_state_t");
    if (expect_seq >= 0 && m.seq != expect_seq)
      throw InputError(path + ": event " + std::to_string(ev->eventnum) + ": seq " +
                       std::to_string(m.seq) + " after " + std::to_string(expect_seq - 1) +
                       " (messages missing from the log)");
    expect_seq = m.seq + 1;
    for (double v : {m.t, m.ft, m.fd, m.phi, m.e, m.phi_w, m.u})
      if (!std::isfinite(v))
        throw InputError(path + ": event " + std::to_string(ev->eventnum) + ": non-finite value");
    d.t.push_back(m.t);
    d.ft.push_back(m.ft * kDegToRad);
    d.fd.push_back(m.fd * kDegToRad);
    d.phi.push_back(m.phi * kDegToRad);
    d.e.push_back(m.e * kDegToRad);
    d.phi_w.push_back(m.phi_w * kDegToRad);
    d.u.push_back(m.u * kDegToRad);
  }
  if (d.t.empty()) throw InputError(path + ": no CYBERCUE_STATE messages in the log");
  return d;
}

}  // namespace cybercue::transport
