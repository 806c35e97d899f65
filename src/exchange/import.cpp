#include "cybercue/exchange/import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "array_file.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/units.h"

namespace cybercue::exchange {
namespace {

const std::set<std::string> kAngleColumns = {"ft", "fd", "phi", "e", "phi_w", "u", "roll", "pitch", "yaw"};

bool IsAngle(const std::string& c) { return kAngleColumns.count(c) > 0; }

std::string SiUnit(const std::string& c) {
  if (c == "t") return "s";
  if (c == "limited") return "1";
  return "m";  // x y z l1..l6
}

std::string Replace(std::string s, const std::string& what, const std::string& with) {
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + with.size()))
    s.replace(p, what.size(), with);
  return s;
}

// A scalar that is a whole YAML number (unquoted), e.g. `phi_w: 0`.
bool AsNumber(const YAML::Node& n, double* v) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  try {
    *v = n.as<double>();
    return std::isfinite(*v);
  } catch (const YAML::Exception&) {
    return false;
  }
}

Mapping Parse(io::YamlMap m) {
  Mapping out;
  out.file = m.file();
  const std::string units = m.String("units", std::string("deg"));
  if (units != "deg" && units != "rad") m.Fail("units", "unknown unit '" + units + "': expected deg or rad");
  io::YamlMap cols = m.Map("columns");
  const auto& known = RunFileColumns();
  std::set<std::string> named;
  for (const std::string& key : cols.Keys()) named.insert(key);
  for (const std::string& key : cols.Keys()) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == key;
    if (!ok) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : " ") + k;
      cols.Fail(key, "unknown run-file column (expected one of: " + list + ")");
    }
  }
  for (const std::string& c : known) {
    if (!named.count(c)) continue;
    ColumnSource s;
    s.column = c;
    s.line = static_cast<int>(cols.node()[c].Mark().line) + 1;
    std::string unit = IsAngle(c) ? units : SiUnit(c);
    const YAML::Node n = cols.Raw(c);
    double v = 0.0;
    if (n.IsMap()) {
      io::YamlMap cm = cols.Map(c);
      if (cm.Has("variable") == cm.Has("value")) cols.Fail(c, "give exactly one of 'variable' and 'value'");
      if (cm.Has("variable")) s.variable = cm.String("variable");
      if (cm.Has("value")) s.constant = cm.Number("value");
      unit = cm.String("units", unit);
      if (IsAngle(c) ? (unit != "deg" && unit != "rad") : unit != SiUnit(c))
        cm.Fail("units", "unknown unit '" + unit + "' for " + c + ": expected " +
                             (IsAngle(c) ? std::string("deg or rad") : SiUnit(c)));
      cm.Finish();
    } else if (AsNumber(n, &v)) {
      s.constant = v;
    } else if (n.IsScalar() && !n.Scalar().empty()) {
      s.variable = n.Scalar();
    } else {
      cols.Fail(c, "expected a variable name, a number, or {variable|value, units}");
    }
    s.degrees = IsAngle(c) && unit == "deg";
    if (c == "t" && s.variable.empty()) cols.Fail(c, "t must be a variable (or leave it out and give sample_rate_hz)");
    out.columns.push_back(s);
  }
  bool any_variable = false;
  for (const auto& s : out.columns) any_variable = any_variable || (!s.variable.empty() && s.column != "t");
  if (!any_variable) m.Fail("columns", "maps no run-file column other than t to a variable");
  const bool has_t = named.count("t") > 0;
  if (m.Has("sample_rate_hz")) {
    if (has_t) m.Fail("sample_rate_hz", "give either columns.t or sample_rate_hz, not both");
    out.sample_rate_hz = m.Number("sample_rate_hz", {}, io::Range::Positive());
    out.t0 = m.Number("t0_s", 0.0);
  } else {
    if (!has_t) m.Fail("columns", "no time: map columns.t to a variable or give sample_rate_hz");
    if (m.Has("t0_s")) m.Fail("t0_s", "only with sample_rate_hz (columns.t gives the time)");
  }
  if (m.Has("runs")) {
    const YAML::Node r = m.Raw("runs");
    if (!r.IsSequence() || r.size() == 0) m.Fail("runs", "expected a non-empty list of run labels");
    std::set<std::string> seen;
    for (const auto& e : r) {
      if (!e.IsScalar()) m.Fail("runs", "expected a list of run labels (numbers or names)");
      if (!seen.insert(e.Scalar()).second) m.Fail("runs", "run label '" + e.Scalar() + "' appears twice");
      out.runs.push_back(e.Scalar());
    }
  }
  const std::string along = m.String("runs_along", std::string(""));
  if (along == "columns")
    out.along = Mapping::Along::kColumns;
  else if (along == "rows")
    out.along = Mapping::Along::kRows;
  else if (!along.empty())
    m.Fail("runs_along", "expected columns (samples x runs) or rows (runs x samples), got '" + along + "'");
  bool templated = false;
  for (const auto& s : out.columns) templated = templated || s.variable.find("{run}") != std::string::npos;
  if (templated && out.runs.empty()) m.Fail("columns", "a variable names '{run}' but no runs are listed");
  if (templated && out.along != Mapping::Along::kNone)
    m.Fail("runs_along", "runs come from '{run}' in the names or from matrices, not both");
  if (!templated && !out.runs.empty() && out.along == Mapping::Along::kNone)
    m.Fail("runs", "no variable names '{run}' (or set runs_along for matrices)");
  const bool several = !out.runs.empty() || out.along != Mapping::Along::kNone;
  out.output = m.String("output", std::string(several ? "{file}-{run}" : "{file}"));
  if (several && out.output.find("{run}") == std::string::npos && out.runs.size() != 1)
    m.Fail("output", "'" + out.output + "' gives every run the same name: add '{run}'");
  m.Finish();
  return out;
}

// Column j (or row j) of a matrix, or the whole vector.
std::vector<double> Slice(const detail::Array& a, Mapping::Along along, size_t j) {
  std::vector<double> v;
  if (along == Mapping::Along::kColumns) {
    for (size_t i = 0; i < a.rows; ++i) v.push_back(a.At(i, j));
  } else if (along == Mapping::Along::kRows) {
    for (size_t i = 0; i < a.cols; ++i) v.push_back(a.At(j, i));
  } else {
    v = a.values;
  }
  return v;
}

std::string Shape(const detail::Array& a) { return std::to_string(a.rows) + " x " + std::to_string(a.cols); }

}  // namespace

const std::vector<std::string>& RunFileColumns() {
  static const std::vector<std::string> c = {"t",    "ft",    "fd",  "phi", "e",  "phi_w", "u",  "x",  "y",  "z",
                                             "roll", "pitch", "yaw", "l1",  "l2", "l3",    "l4", "l5", "l6", "limited"};
  return c;
}

Mapping LoadMapping(const std::string& path) { return Parse(io::YamlMap::LoadFile(path)); }

Mapping ParseMapping(const std::string& text, const std::string& label) {
  return Parse(io::YamlMap::FromString(text, label));
}

std::vector<io::RunData> ImportRuns(const Mapping& m, const std::string& data_file) {
  auto file = detail::OpenArrayFile(data_file);
  auto fail = [&](const ColumnSource& c, const std::string& path, const std::string& why) {
    throw InputError(data_file + ": columns." + c.column + " (variable '" + path + "'): " + why);
  };
  std::map<std::string, detail::Array> cache;
  auto read = [&](const ColumnSource& c, const std::string& path) -> const detail::Array& {
    auto it = cache.find(path);
    if (it == cache.end()) it = cache.emplace(path, file->Read(path, "columns." + c.column)).first;
    return it->second;
  };
  // Runs of a matrix layout: the largest run count of the variables; a
  // single column (row) is shared by every run, e.g. one t for all.
  const bool by_cols = m.along == Mapping::Along::kColumns;
  auto runs_in = [&](const detail::Array& a) { return by_cols ? a.cols : a.rows; };
  std::vector<std::string> labels = m.runs;
  size_t matrix_runs = 0;
  if (m.along != Mapping::Along::kNone) {
    for (const auto& c : m.columns)
      if (!c.variable.empty()) matrix_runs = std::max(matrix_runs, runs_in(read(c, c.variable)));
    if (!labels.empty() && labels.size() != matrix_runs)
      throw InputError(m.file + ": runs: " + std::to_string(labels.size()) + " labels, but " + data_file + " holds " +
                       std::to_string(matrix_runs) + " runs (runs_along: " + (by_cols ? "columns" : "rows") + ")");
    if (labels.empty())
      for (size_t j = 0; j < matrix_runs; ++j) labels.push_back(std::to_string(j + 1));
  }
  const bool several = !labels.empty();
  if (!several) labels.push_back("");
  const std::string stem = std::filesystem::path(data_file).stem().string();
  std::vector<io::RunData> out;
  std::set<std::string> names;
  for (size_t r = 0; r < labels.size(); ++r) {
    std::vector<std::vector<double>> raw(m.columns.size());
    size_t n = 0;
    std::string n_from;
    for (size_t c = 0; c < m.columns.size(); ++c) {
      const ColumnSource& src = m.columns[c];
      if (src.variable.empty()) continue;
      const std::string path = Replace(src.variable, "{run}", labels[r]);
      const detail::Array& a = read(src, path);
      if (m.along == Mapping::Along::kNone && !a.IsVector())
        fail(src, path, "a " + Shape(a) + " matrix: set runs_along (columns: samples x runs; rows: runs x samples)");
      if (m.along != Mapping::Along::kNone) {
        const size_t have = runs_in(a);
        if (have != matrix_runs && have != 1)
          fail(src, path,
               "a " + Shape(a) + " matrix of " + std::to_string(have) + " runs; another variable has " +
                   std::to_string(matrix_runs));
        raw[c] = Slice(a, m.along, have == 1 ? 0 : r);
      } else {
        raw[c] = a.values;
      }
      if (n_from.empty()) {
        n = raw[c].size();
        n_from = "columns." + src.column;
      } else if (raw[c].size() != n) {
        fail(src, path, std::to_string(raw[c].size()) + " samples, " + n_from + " has " + std::to_string(n));
      }
    }
    for (size_t c = 0; c < m.columns.size(); ++c)
      if (m.columns[c].variable.empty()) raw[c].assign(n, m.columns[c].constant);
    io::RunData d;
    d.name = data_file + (several ? "[" + labels[r] + "]" : "");
    d.table.file = data_file;
    for (size_t k = 0; k < n; ++k) d.table.line_of_row.push_back(static_cast<int>(k) + 2);
    if (m.sample_rate_hz > 0.0) {
      d.table.header.push_back("t");
      std::vector<double> t(n);
      for (size_t k = 0; k < n; ++k) t[k] = m.t0 + static_cast<double>(k) / m.sample_rate_hz;
      d.table.columns.push_back(t);
    }
    for (size_t c = 0; c < m.columns.size(); ++c) {
      const ColumnSource& src = m.columns[c];
      std::vector<double> v = raw[c];
      for (size_t k = 0; k < n; ++k) {
        if (!std::isfinite(v[k]))
          fail(src, Replace(src.variable, "{run}", labels[r]), "sample " + std::to_string(k + 1) + " is not finite");
        if (src.column == "t" && k > 0 && !(v[k] > v[k - 1]))
          fail(src, Replace(src.variable, "{run}", labels[r]),
               "time is not increasing at sample " + std::to_string(k + 1));
      }
      // The table in the run file's units (degrees); the record in rad.
      std::vector<double> table = v;
      if (IsAngle(src.column) && !src.degrees)
        for (double& x : table) x *= kRadToDeg;
      d.table.header.push_back(src.column);
      d.table.columns.push_back(table);
      std::vector<double>* rec = nullptr;
      if (src.column == "ft") rec = &d.ft;
      if (src.column == "fd") rec = &d.fd;
      if (src.column == "phi") rec = &d.phi;
      if (src.column == "e") rec = &d.e;
      if (src.column == "phi_w") rec = &d.phi_w;
      if (src.column == "u") rec = &d.u;
      if (rec) {
        *rec = v;
        if (src.degrees)
          for (double& x : *rec) x *= kDegToRad;  // as io::ReadRunCsv
      }
    }
    d.t = d.table.Column("t");
    if (n < 2)
      throw InputError(data_file + ": " + n_from + ": " + std::to_string(n) + " samples; a run needs 2 or more");
    const std::string name = Replace(Replace(m.output, "{file}", stem), "{run}", labels[r]);
    if (!names.insert(name).second)
      throw InputError(m.file + ": output: '" + m.output + "' names two runs of " + data_file + " '" + name + "'");
    d.table.file = name;  // where `cybercue import` writes it (relative to --out)
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<io::RunData> ReadRuns(const std::vector<std::string>& files, const std::string& mapping) {
  std::vector<io::RunData> runs;
  if (mapping.empty()) {
    for (const auto& f : files) runs.push_back(io::ReadRunCsv(f));
    return runs;
  }
  const Mapping m = LoadMapping(mapping);
  for (const auto& f : files)
    for (auto& r : ImportRuns(m, f)) runs.push_back(std::move(r));
  return runs;
}

void WriteImportedRunCsv(const std::string& path, const io::RunData& run) {
  io::AtomicFile out(path);
  std::FILE* f = out.get();
  std::string line;
  for (size_t c = 0; c < run.table.header.size(); ++c) line += (c ? "," : "") + run.table.header[c];
  line += "\n";
  std::fputs(line.c_str(), f);
  char buf[40];
  for (size_t k = 0; k < run.table.rows(); ++k) {
    line.clear();
    for (size_t c = 0; c < run.table.columns.size(); ++c) {
      if (c) line.push_back(',');
      const int len = io::FormatDouble(buf, sizeof buf, run.table.columns[c][k]);
      line.append(buf, static_cast<size_t>(len));
    }
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), f);
  }
  out.Commit();
}

}  // namespace cybercue::exchange
