#pragma once
// Numeric CSV files: a header line of column names, then rows of numbers.
// Used for stick files, run files and batch IK files. Errors name the file and
// line:  <file>:<line>: <problem>.
#include <cstdio>
#include <string>
#include <vector>

#include "cybercue/error.h"

namespace cybercue::io {

struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // columns[c][row]
  std::vector<int> line_of_row;              // 1-based file line of each row

  size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  // Index of a column, or -1.
  int Find(const std::string& name) const;
  // Index of a required column; throws InputError naming the file and column.
  int Require(const std::string& name) const;
  const std::vector<double>& Column(const std::string& name) const {
    return columns[static_cast<size_t>(Require(name))];
  }
};

// Reads the whole file. Rejects: missing file, empty file, ragged rows,
// non-numeric cells and (unless allow_non_finite) NaN or Inf cells.
CsvTable ReadCsv(const std::string& path, bool allow_non_finite = false);

// Writes to <path>.tmp.<pid> and renames over <path> on Commit(), so a failed
// run never leaves a partial output file. The destructor removes an
// uncommitted temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return f_; }
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
};

// Writes `text` to `path` through AtomicFile: the whole file or none of it.
void WriteTextFile(const std::string& path, const std::string& text);
// The whole file as bytes. Throws InputError "<path>: cannot read".
std::string ReadFileBytes(const std::string& path);

// Shortest round-trip decimal text for a double ("%.17g" trimmed via
// std::to_chars), so written runs reproduce bit for bit when read back.
int FormatDouble(char* buf, size_t size, double v);

}  // namespace cybercue::io
