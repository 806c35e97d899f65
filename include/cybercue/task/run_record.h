#pragma once
// The record of one run as columns: the one shape that run files
// (io::ReadRunCsv), host logs (transport::ReadHostLog), the batch runner and
// the identifier (ident::RunSignals is this type) share. t in s; ft, fd, phi,
// e, phi_w in rad; u in rad (the aircraft's input unit, Eq. (2)). Readers fill
// the columns a source has; ft, fd and phi may be empty.
//
// The per-tick form is task::RunRow (run_row.h); the converters between the
// forms are here (rows <-> record), in io/run_csv.h (rows -> CSV -> record) and
// in transport/messages.h (row -> state message -> record). Not tick code:
// these allocate.
#include <string>
#include <vector>

#include "cybercue/task/run_row.h"

namespace cybercue::task {

struct RunRecord {
  std::string name;  // file or label, used in error messages
  std::vector<double> t, ft, fd, phi, e, phi_w, u;
  size_t size() const { return t.size(); }

  // Appends the logged columns of one tick.
  void Append(const RunRow& r) {
    t.push_back(r.t);
    ft.push_back(r.ft);
    fd.push_back(r.fd);
    phi.push_back(r.phi);
    e.push_back(r.e);
    phi_w.push_back(r.phi_w);
    u.push_back(r.u);
  }
};

// The columns of a run's rows, in order.
inline RunRecord ToRunRecord(const std::vector<RunRow>& rows, std::string name = {}) {
  RunRecord r;
  r.name = std::move(name);
  for (auto* c : {&r.t, &r.ft, &r.fd, &r.phi, &r.e, &r.phi_w, &r.u}) c->reserve(rows.size());
  for (const RunRow& row : rows) r.Append(row);
  return r;
}

// The record as rows: k = index, the logged columns; the platform columns
// stay at their defaults (a record carries none). For writing a derived
// record (an average) as a run file.
inline std::vector<RunRow> ToRunRows(const RunRecord& r) {
  std::vector<RunRow> rows(r.size());
  for (size_t k = 0; k < r.size(); ++k) {
    RunRow& w = rows[k];
    w.k = static_cast<int64_t>(k);
    w.t = r.t[k];
    w.ft = r.ft[k];
    w.fd = r.fd[k];
    w.phi = r.phi[k];
    w.e = r.e[k];
    w.phi_w = r.phi_w[k];
    w.u = r.u[k];
  }
  return rows;
}

}  // namespace cybercue::task
