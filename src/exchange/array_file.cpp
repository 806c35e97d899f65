#include "array_file.h"

#include <hdf5.h>
#include <matio.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <limits>
#include <map>

#include "cybercue/error.h"

namespace cybercue::exchange::detail {
namespace {

struct Segment {
  std::string name;
  long index = 0;  // 1-based; 0: none
};

// "runs(2).u" -> {runs,2} {u}; "/a/b" -> {a} {b}.
// MATLAB (matlab = true): '/' or '.' separate, "(k)" indexes. HDF5: only
// '/' separates ('.' is part of names such as "k1-w0.5"), no indexes.
std::vector<Segment> Parse(const std::string& file, const std::string& path, const std::string& key, bool matlab) {
  const bool allow_index = matlab;
  auto fail = [&](const std::string& why) -> std::vector<Segment> {
    throw InputError(file + ": " + key + " (variable '" + path + "'): " + why);
  };
  std::vector<Segment> out;
  std::string cur;
  auto flush = [&](size_t at) {
    if (cur.empty()) {
      if (at != 0) fail("empty name in the path");
      return;
    }
    Segment s;
    const size_t open = cur.find('(');
    if (open != std::string::npos) {
      if (!allow_index) fail("an index \"(k)\" is only meaningful in a MATLAB file");
      if (cur.back() != ')' || open == 0) fail("expected name(k)");
      const std::string num = cur.substr(open + 1, cur.size() - open - 2);
      char* end = nullptr;
      s.index = std::strtol(num.c_str(), &end, 10);
      if (num.empty() || *end != '\0' || s.index < 1) fail("the index must be a whole number >= 1");
      cur.resize(open);
    }
    s.name = cur;
    out.push_back(s);
    cur.clear();
  };
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '/' || (matlab && path[i] == '.'))
      flush(i);
    else
      cur.push_back(path[i]);
  }
  flush(path.size());
  if (out.empty()) fail("empty path");
  return out;
}

template <class T>
void Append(const void* data, size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  for (size_t i = 0; i < n; ++i) out->push_back(static_cast<double>(p[i]));
}

void SilenceMatio(int, char*) {}

class MatFile : public ArrayFile {
 public:
  MatFile(const std::string& file, mat_t* mat, size_t file_size) : file_(file), mat_(mat), file_size_(file_size) {}
  ~MatFile() override {
    for (auto& [name, v] : vars_) Mat_VarFree(v);
    Mat_Close(mat_);
  }
  std::string Kind() const override {
    switch (Mat_GetVersion(mat_)) {
      case MAT_FT_MAT73:
        return "MAT v7.3";
      case MAT_FT_MAT4:
        return "MAT v4";
      default:
        return "MAT v5";
    }
  }
  Array Read(const std::string& path, const std::string& key) override {
    const auto segs = Parse(file_, path, key, true);
    auto fail = [&](const std::string& why) -> Array {
      throw InputError(file_ + ": " + key + " (variable '" + path + "'): " + why);
    };
    matvar_t* v = Top(segs[0].name);
    if (!v) {
      // Listed but unreadable (e.g. dimensions beyond its data) is not "missing".
      matvar_t* info = Mat_VarReadInfo(mat_, segs[0].name.c_str());
      if (info) {
        Mat_VarFree(info);
        return fail("present but unreadable: a malformed or truncated file");
      }
      return fail("not found");
    }
    auto numel = [&](const matvar_t* m) {
      size_t n = 1;
      for (int d = 0; d < m->rank; ++d) {
        if (m->dims[d] != 0 && n > std::numeric_limits<size_t>::max() / m->dims[d]) fail("malformed dimensions");
        n *= m->dims[d];
      }
      return n;
    };
    // Struct fields and cells looked up here, with the bounds libmatio does
    // not check on a malformed file (its own lookup was seen to crash).
    auto field = [&](matvar_t* m, const std::string& name, size_t element) -> matvar_t* {
      const unsigned nf = Mat_VarGetNumberOfFields(m);
      char* const* names = Mat_VarGetStructFieldnames(m);
      const size_t count = numel(m);
      if (!m->data || !names || nf == 0 || element >= count || m->nbytes / sizeof(matvar_t*) < count * nf)
        return nullptr;
      for (unsigned j = 0; j < nf; ++j)
        if (names[j] && name == names[j]) return static_cast<matvar_t**>(m->data)[element * nf + j];
      return nullptr;
    };
    size_t elem = 0;  // element of a struct array whose field comes next
    bool indexed = false;
    for (size_t s = 0; s < segs.size(); ++s) {
      if (s > 0) {
        if (v->class_type != MAT_C_STRUCT) return fail("'" + segs[s - 1].name + "' is not a struct");
        if (!indexed && numel(v) > 1)
          return fail("'" + segs[s - 1].name + "' is an array of " + std::to_string(numel(v)) +
                      " structs: give an element, " + segs[s - 1].name + "(k)");
        v = field(v, segs[s].name, elem);
        if (!v) return fail("no field '" + segs[s].name + "'");
        elem = 0;
        indexed = false;
      }
      if (segs[s].index > 0) {
        const size_t n = numel(v), k = static_cast<size_t>(segs[s].index);
        if (k > n)
          return fail("index " + std::to_string(k) + " beyond the " + std::to_string(n) + " elements of '" +
                      segs[s].name + "'");
        if (v->class_type == MAT_C_CELL) {
          if (!v->data || v->nbytes / sizeof(matvar_t*) < n) return fail("a malformed cell array");
          v = static_cast<matvar_t**>(v->data)[k - 1];
          if (!v) return fail("no such cell");
        } else if (v->class_type == MAT_C_STRUCT) {
          if (s + 1 == segs.size()) return fail("a struct, not an array: name a field");
          elem = k - 1;
          indexed = true;
        } else {
          return fail("'" + segs[s].name + "' is not a struct or cell array");
        }
      }
    }
    if (v->class_type == MAT_C_STRUCT) return fail("a struct, not an array: name a field");
    return ToArray(v, fail);
  }

 private:
  matvar_t* Top(const std::string& name) {
    auto it = vars_.find(name);
    if (it != vars_.end()) return it->second;
    // A malformed header can declare any size, and libmatio allocates what
    // it declares before reading: refuse a variable whose declared numbers
    // could not be in the file (zlib's ratio is at most ~1032:1) from its
    // header alone, before Mat_VarRead allocates them.
    if (matvar_t* info = Mat_VarReadInfo(mat_, name.c_str())) {
      size_t n = 1;
      bool overflow = false;
      for (int d = 0; d < info->rank; ++d) {
        const size_t k = info->dims[d];
        if (k != 0 && n > std::numeric_limits<size_t>::max() / k)
          overflow = true;
        else
          n *= k;
      }
      const size_t es = std::max<size_t>(1, Mat_SizeOfClass(info->class_type));
      Mat_VarFree(info);
      if (overflow || n / 1100 > file_size_ / es + 1) return nullptr;  // "present but unreadable"
    }
    matvar_t* v = Mat_VarRead(mat_, name.c_str());
    if (v) vars_[name] = v;
    return v;
  }
  template <class Fail>
  Array ToArray(matvar_t* v, Fail fail) {
    if (v->isComplex) return fail("complex, expected real numbers");
    if (v->rank > 2) return fail(std::to_string(v->rank) + "-dimensional, expected a vector or a matrix");
    Array a;
    a.rows = v->rank >= 1 ? v->dims[0] : 0;
    a.cols = v->rank >= 2 ? v->dims[1] : 1;
    if (a.cols != 0 && a.rows > std::numeric_limits<size_t>::max() / a.cols) return fail("malformed dimensions");
    const size_t n = a.rows * a.cols;
    // A malformed file can claim any size: the numbers must be in the data
    // libmatio read, and (zlib's ratio is at most ~1032:1) in the file.
    const size_t esize = v->data_size > 0 ? static_cast<size_t>(v->data_size) : 1;
    if (n > 0 && (!v->data || v->nbytes / esize < n || n / 1100 > file_size_ / esize + 1))
      return fail("holds fewer numbers than its dimensions (" + std::to_string(a.rows) + " x " +
                  std::to_string(a.cols) + "): a malformed or truncated file");
    std::vector<double> col;  // MATLAB's column-major order
    col.reserve(n);
    switch (v->class_type) {
      case MAT_C_DOUBLE:
      case MAT_C_SINGLE:
      case MAT_C_INT8:
      case MAT_C_UINT8:
      case MAT_C_INT16:
      case MAT_C_UINT16:
      case MAT_C_INT32:
      case MAT_C_UINT32:
      case MAT_C_INT64:
      case MAT_C_UINT64:
        break;
      case MAT_C_EMPTY:
        return fail("empty");
      default:
        return fail("not a numeric array (a struct, cell, char or sparse variable)");
    }
    switch (v->data_type) {
      case MAT_T_DOUBLE:
        Append<double>(v->data, n, &col);
        break;
      case MAT_T_SINGLE:
        Append<float>(v->data, n, &col);
        break;
      case MAT_T_INT8:
        Append<int8_t>(v->data, n, &col);
        break;
      case MAT_T_UINT8:
        Append<uint8_t>(v->data, n, &col);
        break;
      case MAT_T_INT16:
        Append<int16_t>(v->data, n, &col);
        break;
      case MAT_T_UINT16:
        Append<uint16_t>(v->data, n, &col);
        break;
      case MAT_T_INT32:
        Append<int32_t>(v->data, n, &col);
        break;
      case MAT_T_UINT32:
        Append<uint32_t>(v->data, n, &col);
        break;
      case MAT_T_INT64:
        Append<int64_t>(v->data, n, &col);
        break;
      case MAT_T_UINT64:
        Append<uint64_t>(v->data, n, &col);
        break;
      default:
        return fail("unsupported numeric storage type");
    }
    a.values.resize(n);
    for (size_t j = 0; j < a.cols; ++j)
      for (size_t i = 0; i < a.rows; ++i) a.values[i * a.cols + j] = col[j * a.rows + i];
    return a;
  }

  std::string file_;
  mat_t* mat_;
  size_t file_size_;
  std::map<std::string, matvar_t*> vars_;
};

class H5File : public ArrayFile {
 public:
  H5File(const std::string& file, hid_t id) : file_(file), id_(id) {}
  ~H5File() override { H5Fclose(id_); }
  std::string Kind() const override { return "HDF5"; }
  Array Read(const std::string& path, const std::string& key) override {
    const auto segs = Parse(file_, path, key, false);
    auto fail = [&](const std::string& why) -> Array {
      throw InputError(file_ + ": " + key + " (variable '" + path + "'): " + why);
    };
    std::string p;
    for (const auto& s : segs) {
      p += "/" + s.name;
      if (H5Lexists(id_, p.c_str(), H5P_DEFAULT) <= 0) return fail("not found");
    }
    H5O_info_t info;
    if (H5Oget_info_by_name(id_, p.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_DATASET)
      return fail("a group, expected a dataset");
    const hid_t ds = H5Dopen2(id_, p.c_str(), H5P_DEFAULT);
    if (ds < 0) return fail("cannot open the dataset");
    const hid_t type = H5Dget_type(ds), space = H5Dget_space(ds);
    const H5T_class_t cls = H5Tget_class(type);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[8] = {0};
    if (rank >= 0 && rank <= 8) H5Sget_simple_extent_dims(space, dims, nullptr);
    Array a;
    std::string problem;
    if (cls != H5T_INTEGER && cls != H5T_FLOAT && cls != H5T_ENUM)
      problem = "not a numeric dataset";
    else if (rank > 2 || rank < 0)
      problem = std::to_string(rank) + "-dimensional, expected a vector or a matrix";
    if (problem.empty()) {
      a.rows = rank == 2 ? dims[0] : 1;
      a.cols = rank == 2 ? dims[1] : (rank == 1 ? dims[0] : 1);
      a.values.resize(a.rows * a.cols);
      if (!a.values.empty() && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) < 0)
        problem = "cannot be read as numbers";
    }
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(ds);
    if (!problem.empty()) return fail(problem);
    if (a.values.empty()) return fail("empty");
    return a;
  }

 private:
  std::string file_;
  hid_t id_;
};

// A MAT v5 file is a 128-byte header and then top-level elements, each an
// 8-byte tag (type, byte count; count padded to 8 unless compressed) and its
// data. libmatio reads a variable cut off by a truncated file as if the
// missing bytes were there (seen: a t column ending in zeros), so the
// elements' extents are checked against the file's size first. Returns the
// problem, or "".
std::string CheckMat5Extent(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const auto size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  std::vector<unsigned char> head(128);
  in.read(reinterpret_cast<char*>(head.data()), 128);
  if (in.gcount() < 128) return "";  // not v5 (v4 has no header); matio decides
  const uint16_t version = static_cast<uint16_t>(head[124] | (head[125] << 8));
  const bool swap = head[126] == 'M' && head[127] == 'I';
  const bool le = head[126] == 'I' && head[127] == 'M';
  if (!le && !swap) return "";
  if ((swap ? static_cast<uint16_t>((version >> 8) | (version << 8)) : version) != 0x0100) return "";  // v7.3: HDF5
  auto u32 = [&](const unsigned char* b) {
    return swap ? (uint32_t(b[0]) << 24 | uint32_t(b[1]) << 16 | uint32_t(b[2]) << 8 | b[3])
                : (uint32_t(b[3]) << 24 | uint32_t(b[2]) << 16 | uint32_t(b[1]) << 8 | b[0]);
  };
  uint64_t at = 128;
  while (at < size) {
    unsigned char tag[8];
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(tag), 8);
    if (in.gcount() < 8) return "truncated: an element tag at byte " + std::to_string(at) + " is cut off";
    const uint32_t type = u32(tag), bytes = u32(tag + 4);
    uint64_t next = at + 8 + bytes;
    if (type != 15) next = at + 8 + ((static_cast<uint64_t>(bytes) + 7) / 8) * 8;  // 15: miCOMPRESSED
    if (at + 8 + bytes > size)
      return "truncated: the element at byte " + std::to_string(at) + " needs " + std::to_string(bytes) +
             " bytes, the file ends " + std::to_string(size - at - 8) + " bytes after its tag";
    at = next;
  }
  return "";
}

}  // namespace

std::unique_ptr<ArrayFile> OpenArrayFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open");
  char magic[8] = {0};
  in.read(magic, 8);
  static const char kHdf5[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (in.gcount() == 8 && std::memcmp(magic, kHdf5, 8) == 0) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become our one line
    const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw InputError(file + ": not a readable HDF5 file");
    return std::make_unique<H5File>(file, id);
  }
  in.close();
  if (const std::string bad = CheckMat5Extent(file); !bad.empty()) throw InputError(file + ": " + bad);
  Mat_LogInitFunc("cybercue", SilenceMatio);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // matio reads v7.3 through libhdf5
  mat_t* mat = Mat_Open(file.c_str(), MAT_ACC_RDONLY);
  if (!mat) throw InputError(file + ": neither a MATLAB .mat (v4, v5, v7.3) nor an HDF5 file");
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  return std::make_unique<MatFile>(file, mat, ec ? 0 : static_cast<size_t>(size));
}

}  // namespace cybercue::exchange::detail
