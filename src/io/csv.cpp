#include "cybercue/io/csv.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace cybercue::io {
namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  cells.push_back(cur);
  for (auto& s : cells) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = (b == std::string::npos) ? std::string() : s.substr(b, e - b + 1);
  }
  return cells;
}

}  // namespace

int CsvTable::Find(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

int CsvTable::Require(const std::string& name) const {
  const int i = Find(name);
  if (i < 0) throw InputError(file + ":1: missing column '" + name + "'");
  return i;
}

CsvTable ReadCsv(const std::string& path, bool allow_non_finite) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  CsvTable t;
  t.file = path;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) {
      if (t.header.empty()) continue;
      continue;  // tolerate blank lines (e.g. trailing)
    }
    auto cells = SplitLine(line);
    if (t.header.empty()) {
      for (auto& c : cells) {
        if (c.empty()) throw InputError(path + ":" + std::to_string(lineno) + ": empty column name");
        double dummy;
        auto r = std::from_chars(c.data(), c.data() + c.size(), dummy);
        if (r.ec == std::errc() && r.ptr == c.data() + c.size())
          throw InputError(path + ":" + std::to_string(lineno) +
                           ": expected a header line of column names, got numbers");
      }
      t.header = cells;
      t.columns.assign(cells.size(), {});
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError(path + ":" + std::to_string(lineno) + ": expected " + std::to_string(t.header.size()) +
                       " values, got " + std::to_string(cells.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& s = cells[c];
      double v = 0;
      const char* b = s.data();
      const char* e = s.data() + s.size();
      if (!s.empty() && *b == '+') ++b;
      auto r = std::from_chars(b, e, v);
      if (s.empty() || r.ec != std::errc() || r.ptr != e) {
        // from_chars rejects "inf"/"nan" spellings in some forms; handle them explicitly.
        if (s == "nan" || s == "NaN" || s == "-nan" || s == "inf" || s == "-inf" || s == "Inf" || s == "-Inf") {
          v = (s.find("nan") != std::string::npos || s.find("NaN") != std::string::npos)
                  ? std::nan("")
                  : (s[0] == '-' ? -INFINITY : INFINITY);
        } else {
          throw InputError(path + ":" + std::to_string(lineno) + ": column '" + t.header[c] + "': not a number: '" + s +
                           "'");
        }
      }
      if (!allow_non_finite && !std::isfinite(v))
        throw InputError(path + ":" + std::to_string(lineno) + ": column '" + t.header[c] + "': value is " +
                         (std::isnan(v) ? "NaN" : "infinite"));
      t.columns[c].push_back(v);
    }
    t.line_of_row.push_back(lineno);
  }
  if (t.header.empty()) throw InputError(path + ": file is empty");
  return t;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  f_ = std::fopen(tmp_.c_str(), "w");
  if (!f_) throw InputError(path_ + ": cannot open for writing: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
  if (!committed_) std::remove(tmp_.c_str());
}

void AtomicFile::Commit() {
  if (std::fflush(f_) != 0 || std::fclose(f_) != 0) {
    f_ = nullptr;
    throw InputError(path_ + ": write failed: " + std::strerror(errno));
  }
  f_ = nullptr;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_ + ": cannot rename temporary file: " + std::strerror(errno));
  committed_ = true;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size())
    throw InputError(path + ": write failed: " + std::strerror(errno));
  f.Commit();
}

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

int FormatDouble(char* buf, size_t size, double v) {
  if (v == 0.0) v = 0.0;  // print -0 as 0
  auto r = std::to_chars(buf, buf + size, v);
  return static_cast<int>(r.ptr - buf);
}

}  // namespace cybercue::io
