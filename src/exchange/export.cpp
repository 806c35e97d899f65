#include "cybercue/exchange/export.h"

#include <hdf5.h>
#include <matio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <yaml-cpp/yaml.h>

#include "cybercue/error.h"
#include "cybercue/exchange/import.h"
#include "cybercue/units.h"

namespace cybercue::exchange {
namespace {

namespace fs = std::filesystem;

std::string UnitOf(const std::string& column) {
  static const std::set<std::string> angle = {"ft", "fd", "phi", "e", "phi_w", "u", "roll", "pitch", "yaw"};
  if (column == "t") return "s";
  if (angle.count(column)) return "deg";
  if (column == "x" || column == "y" || column == "z" || (column.size() == 2 && column[0] == 'l')) return "m";
  return "1";
}

// A JSON number list (null as NaN), or false.
bool NumberList(const YAML::Node& n, std::vector<double>* out) {
  if (!n.IsSequence()) return false;
  for (const auto& e : n) {
    if (e.IsNull()) {
      out->push_back(kNaN);
      continue;
    }
    if (!e.IsScalar() || e.Tag() == "!") return false;
    if (e.Scalar() == "true" || e.Scalar() == "false") return false;
    try {
      out->push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      return false;
    }
  }
  return true;
}

enum class Kind { kNumber, kBool, kString, kNull };
Kind ScalarKind(const YAML::Node& n, double* v) {
  if (n.IsNull()) return Kind::kNull;
  if (n.Tag() == "!") return Kind::kString;
  if (n.Scalar() == "true" || n.Scalar() == "false") return Kind::kBool;
  try {
    *v = n.as<double>();
    return Kind::kNumber;
  } catch (const YAML::Exception&) {
    return Kind::kString;
  }
}

YAML::Node LoadJson(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": not a readable JSON result: " + e.msg);
  }
}

// ---------------------------------------------------------------- MAT
matvar_t* MatDouble(const std::vector<double>& v, bool column) {
  size_t dims[2] = {column ? v.size() : 1, column ? 1 : v.size()};
  if (v.empty()) dims[0] = dims[1] = 0;
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                       v.empty() ? nullptr : const_cast<double*>(v.data()), 0);
}
matvar_t* MatChar(const std::string& s) {
  size_t dims[2] = {1, s.size()};
  if (s.empty()) dims[0] = dims[1] = 0;
  return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, s.empty() ? nullptr : const_cast<char*>(s.data()), 0);
}
matvar_t* MatBool(bool b) {
  size_t dims[2] = {1, 1};
  uint8_t v = b ? 1 : 0;
  return Mat_VarCreate(nullptr, MAT_C_UINT8, MAT_T_UINT8, 2, dims, &v, MAT_F_LOGICAL);
}
matvar_t* MatCell(std::vector<matvar_t*> items) {
  size_t dims[2] = {1, items.size()};
  matvar_t* c = Mat_VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
  for (size_t i = 0; i < items.size(); ++i) Mat_VarSetCell(c, static_cast<int>(i), items[i]);
  return c;
}
// A 1 x count struct array with these fields; values[i][f] per element.
matvar_t* MatStruct(const char* name, const std::vector<std::string>& fields,
                    const std::vector<std::vector<matvar_t*>>& values) {
  std::vector<const char*> f;
  for (const auto& s : fields) f.push_back(s.c_str());
  size_t dims[2] = {1, values.size()};
  matvar_t* v = Mat_VarCreateStruct(name, 2, dims, f.data(), static_cast<unsigned>(f.size()));
  for (size_t i = 0; i < values.size(); ++i)
    for (size_t j = 0; j < fields.size(); ++j) Mat_VarSetStructFieldByName(v, f[j], i, values[i][j]);
  return v;
}

matvar_t* MatFromJson(const YAML::Node& n) {
  if (n.IsMap()) {
    std::vector<std::string> fields;
    std::vector<std::vector<matvar_t*>> vals(1);
    std::set<std::string> used;
    for (const auto& kv : n) {
      std::string f = MatlabName(kv.first.Scalar());
      while (!used.insert(f).second) f += "_";
      fields.push_back(f);
      vals[0].push_back(MatFromJson(kv.second));
    }
    return MatStruct(nullptr, fields, vals);
  }
  if (n.IsSequence()) {
    std::vector<double> nums;
    if (NumberList(n, &nums)) return MatDouble(nums, false);
    std::vector<matvar_t*> items;
    for (const auto& e : n) items.push_back(MatFromJson(e));
    return MatCell(items);
  }
  double v = 0.0;
  switch (ScalarKind(n, &v)) {
    case Kind::kNull:
      return MatDouble({kNaN}, false);
    case Kind::kBool:
      return MatBool(n.Scalar() == "true");
    case Kind::kNumber:
      return MatDouble({v}, false);
    case Kind::kString:
      break;
  }
  return MatChar(n.Scalar());
}

void WriteMat(const std::string& path, bool v73, const std::vector<io::RunData>& runs,
              const std::vector<std::string>& run_names, const std::vector<std::string>& result_files,
              const std::vector<std::string>& result_names) {
  Mat_LogInitFunc("cybercue", [](int, char*) {});
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
  if (!mat) throw InputError(path + ": cannot create the .mat file");
  auto write = [&](matvar_t* v) {
    const int rc = Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    if (rc != 0) {
      Mat_Close(mat);
      throw InputError(path + ": writing a variable failed");
    }
  };
  if (!runs.empty()) {
    // Columns: the union of the runs' columns, run-file order first.
    std::vector<std::string> cols;
    std::set<std::string> seen;
    for (const auto& c : RunFileColumns())
      for (const auto& r : runs)
        if (r.table.Find(c) >= 0 && seen.insert(c).second) cols.push_back(c);
    for (const auto& r : runs)
      for (const auto& c : r.table.header)
        if (seen.insert(c).second) cols.push_back(c);
    std::vector<std::string> fields = {"name"};
    for (const auto& c : cols) fields.push_back(MatlabName(c));
    std::vector<std::vector<matvar_t*>> vals;
    for (size_t i = 0; i < runs.size(); ++i) {
      std::vector<matvar_t*> e = {MatChar(run_names[i])};
      for (const auto& c : cols) {
        const int k = runs[i].table.Find(c);
        e.push_back(MatDouble(k >= 0 ? runs[i].table.columns[static_cast<size_t>(k)] : std::vector<double>{}, true));
      }
      vals.push_back(e);
    }
    write(MatStruct("runs", fields, vals));
    std::vector<std::string> uf;
    std::vector<std::vector<matvar_t*>> uv(1);
    for (const auto& c : cols) {
      uf.push_back(MatlabName(c));
      uv[0].push_back(MatChar(UnitOf(c)));
    }
    write(MatStruct("run_units", uf, uv));
  }
  if (!result_files.empty()) {
    std::vector<matvar_t*> items, names;
    for (size_t i = 0; i < result_files.size(); ++i) {
      items.push_back(MatFromJson(LoadJson(result_files[i])));
      names.push_back(MatChar(result_names[i]));
    }
    matvar_t* r = MatCell(items);
    r->name = strdup("results");
    write(r);
    matvar_t* n = MatCell(names);
    n->name = strdup("result_files");
    write(n);
  }
  if (Mat_Close(mat) != 0) throw InputError(path + ": closing the .mat file failed");
}

// ---------------------------------------------------------------- HDF5
class H5Writer {
 public:
  explicit H5Writer(const std::string& path) : path_(path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (id_ < 0) throw InputError(path + ": cannot create the HDF5 file");
    lcpl_ = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl_, 1);
  }
  ~H5Writer() {
    H5Pclose(lcpl_);
    if (id_ >= 0) H5Fclose(id_);
  }
  void Close() {
    const herr_t rc = H5Fclose(id_);
    id_ = -1;
    if (rc < 0) throw InputError(path_ + ": closing the HDF5 file failed");
  }
  void Group(const std::string& p) {
    if (H5Lexists(id_, p.c_str(), H5P_DEFAULT) > 0) return;
    const hid_t g = H5Gcreate2(id_, p.c_str(), lcpl_, H5P_DEFAULT, H5P_DEFAULT);
    Check(g, p);
    H5Gclose(g);
  }
  hid_t Doubles(const std::string& p, const std::vector<double>& v, bool scalar) {
    const hsize_t n = v.size();
    const hid_t space = scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
    const hid_t ds = H5Dcreate2(id_, p.c_str(), H5T_IEEE_F64LE, space, lcpl_, H5P_DEFAULT, H5P_DEFAULT);
    Check(ds, p);
    if (!v.empty()) Check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), p);
    H5Sclose(space);
    return ds;
  }
  void Uint8(const std::string& p, uint8_t b) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t ds = H5Dcreate2(id_, p.c_str(), H5T_STD_U8LE, space, lcpl_, H5P_DEFAULT, H5P_DEFAULT);
    Check(ds, p);
    Check(H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, &b), p);
    H5Sclose(space);
    H5Dclose(ds);
  }
  void String(const std::string& p, const std::string& s) {
    const hid_t t = StrType(s), space = H5Screate(H5S_SCALAR);
    const hid_t ds = H5Dcreate2(id_, p.c_str(), t, space, lcpl_, H5P_DEFAULT, H5P_DEFAULT);
    Check(ds, p);
    Check(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.empty() ? "" : s.c_str()), p);
    H5Sclose(space);
    H5Tclose(t);
    H5Dclose(ds);
  }
  void Attribute(hid_t obj, const std::string& name, const std::string& s) {
    const hid_t t = StrType(s), space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(obj, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT);
    Check(a, name);
    Check(H5Awrite(a, t, s.empty() ? "" : s.c_str()), name);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(t);
  }
  void Json(const std::string& p, const YAML::Node& n) {
    if (n.IsMap()) {
      Group(p);
      for (const auto& kv : n) Json(Child(p, kv.first.Scalar()), kv.second);
      return;
    }
    if (n.IsSequence()) {
      std::vector<double> nums;
      if (NumberList(n, &nums)) {
        H5Dclose(Doubles(p, nums, false));
        return;
      }
      Group(p);
      size_t i = 0;
      for (const auto& e : n) Json(Child(p, std::to_string(i++)), e);
      return;
    }
    double v = 0.0;
    switch (ScalarKind(n, &v)) {
      case Kind::kNull:
        H5Dclose(Doubles(p, {kNaN}, true));
        return;
      case Kind::kNumber:
        H5Dclose(Doubles(p, {v}, true));
        return;
      case Kind::kBool:
        Uint8(p, n.Scalar() == "true");
        return;
      case Kind::kString:
        String(p, n.Scalar());
        return;
    }
  }
  // '/' separates groups: a name gets '_' for it; "" and "." become "_".
  static std::string H5Name(const std::string& name) {
    std::string s;
    for (char c : name) s.push_back(c == '/' ? '_' : c);
    if (s.empty() || s == ".") s.assign(1, '_');
    return s;
  }
  // parent + '/' + H5Name(name)
  static std::string Child(const std::string& parent, const std::string& name) {
    std::string p = parent;
    p.push_back('/');
    p.append(H5Name(name));
    return p;
  }

 private:
  static hid_t StrType(const std::string& s) {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, std::max<size_t>(1, s.size()));
    H5Tset_cset(t, H5T_CSET_UTF8);
    H5Tset_strpad(t, H5T_STR_NULLPAD);
    return t;
  }
  void Check(long long rc, const std::string& what) const {
    if (rc < 0) throw InputError(path_ + ": writing '" + what + "' failed");
  }
  std::string path_;
  hid_t id_ = -1;
  hid_t lcpl_ = -1;
};

void WriteHdf5(const std::string& path, const std::vector<io::RunData>& runs, const std::vector<std::string>& run_names,
               const std::vector<std::string>& result_files, const std::vector<std::string>& result_names) {
  H5Writer w(path);
  for (size_t i = 0; i < runs.size(); ++i) {
    std::string g = "/runs";
    for (const auto& part : fs::path(run_names[i])) g = H5Writer::Child(g, part.string());
    w.Group(g);
    const auto& t = runs[i].table;
    for (size_t c = 0; c < t.header.size(); ++c) {
      const hid_t ds = w.Doubles(H5Writer::Child(g, t.header[c]), t.columns[c], false);
      w.Attribute(ds, "units", UnitOf(t.header[c]));
      H5Dclose(ds);
    }
  }
  for (size_t i = 0; i < result_files.size(); ++i) {
    std::string g = "/results";
    for (const auto& part : fs::path(result_names[i])) g = H5Writer::Child(g, part.string());
    w.Json(g, LoadJson(result_files[i]));
  }
  w.Close();
}

}  // namespace

std::string MatlabName(const std::string& key) {
  std::string s;
  for (char c : key) s.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_');
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = "x" + s;
  if (s.size() > 63) s.resize(63);
  return s;
}

ExportFormat ParseExportFormat(const std::string& format, const std::string& out) {
  std::string f = format;
  if (f.empty()) {
    const std::string ext = fs::path(out).extension().string();
    if (ext == ".mat") return ExportFormat::kMat5;
    if (ext == ".h5" || ext == ".hdf5") return ExportFormat::kHdf5;
    throw InputError(out + ": --out: unknown extension '" + ext + "': give --format mat, mat73 or hdf5");
  }
  if (f == "mat" || f == "mat5") return ExportFormat::kMat5;
  if (f == "mat73") return ExportFormat::kMat73;
  if (f == "hdf5" || f == "h5") return ExportFormat::kHdf5;
  throw InputError("--format: unknown format '" + f + "': expected mat (v5), mat73 or hdf5");
}

std::vector<std::string> ExportNames(const std::vector<std::string>& paths) {
  std::vector<fs::path> abs;
  for (const auto& p : paths) abs.push_back(fs::absolute(p).lexically_normal());
  fs::path common = abs.empty() ? fs::path() : abs[0].parent_path();
  for (const auto& p : abs) {
    const fs::path parent = p.parent_path();  // one object: its iterators compare
    fs::path c;
    auto a = common.begin();
    auto b = parent.begin();
    for (; a != common.end() && b != parent.end() && *a == *b; ++a, ++b) c /= *a;
    common = c;
  }
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (size_t i = 0; i < abs.size(); ++i) {
    fs::path rel = abs[i].lexically_relative(common);
    rel.replace_extension();
    out.push_back(rel.generic_string());
    if (!seen.insert(out.back()).second)
      throw InputError(paths[i] + ": a second file named '" + out.back() + "' (give each run or result once)");
  }
  return out;
}

void WriteExport(const std::string& out, ExportFormat format, const std::vector<io::RunData>& runs,
                 const std::vector<std::string>& run_names, const std::vector<std::string>& result_files) {
  if (runs.empty() && result_files.empty()) throw InputError(out + ": nothing to export: give run or result files");
  const std::vector<std::string> result_names = ExportNames(result_files);
  for (const auto& f : result_files) LoadJson(f);  // a bad result fails before any output
  // A run without a file table (a host log's record) is written from its
  // record, in the run file's units.
  std::vector<io::RunData> filled;
  for (const auto& r : runs) {
    filled.push_back(r);
    io::CsvTable& t = filled.back().table;
    if (!t.header.empty()) continue;
    auto add = [&](const char* name, const std::vector<double>& v, double scale) {
      if (v.size() != r.t.size()) return;
      t.header.push_back(name);
      t.columns.push_back(v);
      for (double& x : t.columns.back()) x *= scale;
    };
    add("t", r.t, 1.0);
    add("ft", r.ft, kRadToDeg);
    add("fd", r.fd, kRadToDeg);
    add("phi", r.phi, kRadToDeg);
    add("e", r.e, kRadToDeg);
    add("phi_w", r.phi_w, kRadToDeg);
    add("u", r.u, kRadToDeg);
  }
  const std::string tmp = out + ".tmp." + std::to_string(::getpid());
  try {
    if (format == ExportFormat::kHdf5)
      WriteHdf5(tmp, filled, run_names, result_files, result_names);
    else
      WriteMat(tmp, format == ExportFormat::kMat73, filled, run_names, result_files, result_names);
    fs::rename(tmp, out);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace cybercue::exchange
