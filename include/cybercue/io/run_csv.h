#pragma once
// Run files: header t,ft,fd,phi,e,phi_w,u, one row per tick, then the
// platform columns x,y,z (m), roll,pitch,yaw (deg) of the pose setpoint,
// l1..l6 (m) leg setpoints and limited (0/1); more columns may follow. Angles are in degrees. u is in the aircraft's input unit, which Eq.
// (2) maps to roll, so files give it in degrees of roll-equivalent like the
// angles (the seed's pilot gains are then dimensionless); inside cybercue it
// is rad like everything else. Stick files: columns t,u (same units) at the
// task's sample rate, one row per tick.
#include <string>
#include <vector>

#include "cybercue/io/csv.h"
#include "cybercue/task/run_record.h"
#include "cybercue/task/run_row.h"

namespace cybercue::io {

// Extra columns a writer appends after the seven standard ones.
struct ExtraColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // values[col][row]
};

// Writes atomically: either the whole file appears or none of it.
void WriteRunCsv(const std::string& path, const std::vector<task::RunRow>& rows, const ExtraColumns* extra = nullptr);

// Loads u[k] for k = 0..ticks-1 from a t,u file sampled at dt. Rejects a
// missing or non-monotonic t column, fewer than `ticks` rows, a sample rate
// other than 1/dt, t not starting at 0, and NaN or Inf anywhere.
std::vector<double> LoadStickCsv(const std::string& path, double dt, long long ticks);

// A run read back: the record (task/run_record.h; name = the file, angles
// and u converted to rad) and every column as written.
struct RunData : task::RunRecord {
  CsvTable table;
};
RunData ReadRunCsv(const std::string& path);

}  // namespace cybercue::io
