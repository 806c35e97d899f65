#pragma once
// Strict YAML access for every config file cybercue reads (experiment, pilot,
// platform, washout, plan). Each accessor records the key it read; Finish()
// rejects keys nobody read, so a typo is an error, not a silently ignored
// setting. Every error is one line:  <file>:<line>: <key.path>: <problem>.
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "cybercue/error.h"

namespace cybercue::io {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool allow_infinite = false;  // e.g. a washout break frequency of .inf

  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  bool Contains(double v) const;
  std::string Describe() const;
};

class YamlMap {
 public:
  // Parses a file; parse errors and a non-map top level become InputError.
  static YamlMap LoadFile(const std::string& file);
  static YamlMap FromString(const std::string& text, const std::string& file_label);
  YamlMap(YAML::Node node, std::string file, std::string path);

  bool Has(const std::string& key) const;
  // Required when def is empty. Non-finite values are rejected unless the
  // range allows infinity; NaN is always rejected.
  double Number(const std::string& key, std::optional<double> def = {}, Range range = {});
  long long Integer(const std::string& key, std::optional<long long> def = {}, Range range = {});
  std::vector<double> Numbers(const std::string& key, size_t expected_size = 0, Range range = {});
  // A list of fixed-size numeric rows, e.g. 6 x [x, y, z].
  std::vector<std::vector<double>> NumberRows(const std::string& key, size_t rows, size_t cols);
  std::string String(const std::string& key, std::optional<std::string> def = {});
  std::vector<std::string> Strings(const std::string& key);
  bool Bool(const std::string& key, std::optional<bool> def = {});
  YamlMap Map(const std::string& key);
  // An optional nested map: the map when present, else an empty one (so its
  // readers apply their defaults); the key is marked as read either way.
  YamlMap MapOrEmpty(const std::string& key);
  std::vector<YamlMap> MapList(const std::string& key);
  // Keys of this map in file order (for maps keyed by name, e.g. subjects).
  std::vector<std::string> Keys() const;
  // Marks a key as read without interpreting it.
  YAML::Node Raw(const std::string& key);

  // Throws on any key that was present but never read.
  void Finish() const;
  // Restricts the map to exactly these keys: an unknown key is an error and a
  // missing one too (used where the interface fixes the key set, e.g. pilot files).
  void RequireExactly(const std::vector<std::string>& keys) const;

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
  void Check(bool ok, const std::string& key, const std::string& problem) const {
    if (!ok) Fail(key, problem);
  }
  const std::string& file() const { return file_; }
  std::string KeyPath(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Get(const std::string& key) const;
  std::string Where(const YAML::Node& n) const;
  double ToNumber(const YAML::Node& n, const std::string& key, Range range) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> read_;
};

// Resolves a path relative to the directory of `relative_to_file` unless it is
// absolute.
std::string ResolveRelative(const std::string& path, const std::string& relative_to_file);

}  // namespace cybercue::io
