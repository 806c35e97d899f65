#pragma once
// Run data out of MATLAB .mat files (v4, v5 and v7.3, read with libmatio)
// and HDF5 files (libhdf5), by a mapping file (YAML) that names the
// variables. Imported runs are io::RunData exactly as io::ReadRunCsv makes
// them (t in s, angles and u in rad, the table in the run file's units:
// degrees), so identify, frf and experiment take them like run CSVs; for
// degree data they are the same doubles, bit for bit, as the run CSV holding
// the file's numbers. docs/data-exchange.md documents the mapping:
//
//   columns:                # run-file column: variable (or a number: a constant column)
//     t: time               # s; or leave t out and give sample_rate_hz
//     ft: ft                # angles and u in `units`
//     fd: fd
//     e: e
//     phi_w: phi_w          # 0: no motion
//     u: {variable: stick, units: rad}
//   units: deg              # deg (default, as run CSVs) or rad
//   sample_rate_hz: 100     # only without columns.t: t = t0_s + k / rate
//   t0_s: 0
//   runs: [1, 2, 3]         # '{run}' in variable names is each of these ...
//   runs_along: columns     # ... or each variable is samples x runs (rows: runs x samples)
//   output: "{file}-{run}"  # run names, and the CSV paths `cybercue import` writes
//
// Variable paths: '/' or '.' between MATLAB struct fields, '/' between HDF5
// groups ('.' is part of an HDF5 name), "(k)" a 1-based element of a MATLAB
// struct or cell array ("runs({run}).u").
#include <string>
#include <vector>

#include "cybercue/io/run_csv.h"

namespace cybercue::exchange {

// One run-file column as the mapping gives it.
struct ColumnSource {
  std::string column;    // run-file column name (t, ft, ..., limited)
  std::string variable;  // variable path with '{run}'; empty: `constant`
  double constant = 0.0;
  bool degrees = true;  // angle columns: the file holds degrees (else rad)
  int line = 0;         // line in the mapping file
};

struct Mapping {
  std::string file;                   // the mapping file, for messages
  std::vector<ColumnSource> columns;  // in run-file order (t first when mapped)
  double sample_rate_hz = 0.0;        // > 0 when t is not mapped
  double t0 = 0.0;                    // s, with sample_rate_hz
  std::vector<std::string> runs;      // '{run}' values; empty: one run (or one per matrix column/row)
  enum class Along { kNone, kColumns, kRows } along = Along::kNone;
  std::string output = "{file}";  // '{file}' = data file stem, '{run}' = run label
};

// The run-file columns a mapping may name, in file order; angle columns
// (degrees in run files) are ft fd phi e phi_w u roll pitch yaw.
const std::vector<std::string>& RunFileColumns();

// Strict: unknown keys, unknown columns and units, t and sample_rate_hz both
// or neither, runs_along with '{run}', a duplicate run label are errors
// "<mapping>:<line>: <key>: <problem>".
Mapping LoadMapping(const std::string& path);
Mapping ParseMapping(const std::string& yaml_text, const std::string& label);

// The runs of one data file: name = output with {file} and {run} filled in,
// vectors in SI, table = the mapped columns in run-file units. Throws
// InputError "<data file>: columns.<col> (variable '<path>'): <problem>" for
// a missing variable, a wrong length or shape, a non-numeric variable, a
// non-finite or non-increasing t.
std::vector<io::RunData> ImportRuns(const Mapping& mapping, const std::string& data_file);

// Run CSVs (mapping empty), else every run of every data file by the mapping.
std::vector<io::RunData> ReadRuns(const std::vector<std::string>& files, const std::string& mapping = "");

// The run as a run CSV (the table's columns, shortest round-trip decimals),
// written atomically.
void WriteImportedRunCsv(const std::string& path, const io::RunData& run);

}  // namespace cybercue::exchange
