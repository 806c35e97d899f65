#include "cybercue/ident/runs.h"

#include <cstdio>

#include "cybercue/io/csv.h"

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

void WriteResultJson(const std::string& path, const Result& r) { io::WriteTextFile(path, ToJson(r)); }

}  // namespace cybercue::ident
