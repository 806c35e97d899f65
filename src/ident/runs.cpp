#include "cybercue/ident/runs.h"

#include "cybercue/error.h"

namespace cybercue::ident {

std::vector<RunSignals> ToRunSignals(const std::vector<io::RunData>& runs) {
  std::vector<RunSignals> out;
  out.reserve(runs.size());
  for (const auto& r : runs) {
    RunSignals s;
    s.name = r.file;
    s.t = r.t;
    s.ft = r.ft;
    s.fd = r.fd;
    s.e = r.e;
    s.phi_w = r.phi_w;
    s.u = r.u;
    s.phi = r.phi;
    if (s.e.empty()) throw InputError(r.file + ": missing column 'e'");
    if (s.phi_w.empty()) throw InputError(r.file + ": missing column 'phi_w'");
    if (s.u.empty()) throw InputError(r.file + ": missing column 'u'");
    out.push_back(std::move(s));
  }
  return out;
}

Result Identify(const std::vector<io::RunData>& runs, const Options& options) {
  return Identify(ToRunSignals(runs), options);
}

io::RunData AverageRuns(const std::vector<io::RunData>& runs) {
  if (runs.empty()) throw InputError("average: no runs");
  for (const auto& r : runs)
    if (r.phi.empty()) throw InputError(r.file + ": missing column 'phi'");
  RunSignals avg = AverageRunSignals(ToRunSignals(runs));
  io::RunData a;
  a.file = runs.front().file;
  a.t = std::move(avg.t);
  a.ft = std::move(avg.ft);
  a.fd = std::move(avg.fd);
  a.phi = std::move(avg.phi);
  a.e = std::move(avg.e);
  a.phi_w = std::move(avg.phi_w);
  a.u = std::move(avg.u);
  return a;
}

}  // namespace cybercue::ident
