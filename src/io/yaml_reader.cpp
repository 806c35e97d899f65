#include "cybercue/io/yaml_reader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cybercue::io {
namespace {

// A key as text. A key that is a list or a map ({[a]: 1}) is an input error,
// not a YAML::BadConversion escaping the loader; a null key reads "null" as
// yaml-cpp's as<std::string>() gives it.
std::string KeyText(const YAML::Node& k, const std::string& file, const std::string& path) {
  if (k.IsNull()) return "null";
  if (!k.IsScalar()) {
    const auto m = k.Mark();
    throw InputError(file + (m.line >= 0 ? ":" + std::to_string(m.line + 1) : "") + ": " +
                     (path.empty() ? "top level" : "'" + path + "'") +
                     ": keys must be plain strings, not lists or maps");
  }
  return k.Scalar();
}

}  // namespace

bool Range::Contains(double v) const {
  if (std::isnan(v)) return false;
  if (std::isinf(v) && !allow_infinite) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  std::ostringstream os;
  os << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return os.str();
}

YamlMap YamlMap::LoadFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return FromString(ss.str(), file);
}

YamlMap YamlMap::FromString(const std::string& text, const std::string& file_label) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_label + ":" + std::to_string(e.mark.line + 1) + ": YAML parse error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(file_label + ": top level must be a mapping of keys");
  return YamlMap(root, file_label, "");
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    const std::string where = path_.empty() ? "top level" : "'" + path_ + "'";
    throw InputError(Where(node_) + ": " + where + ": expected a mapping of keys");
  }
}

std::string YamlMap::Where(const YAML::Node& n) const {
  const auto m = n.Mark();
  if (m.line >= 0) return file_ + ":" + std::to_string(m.line + 1);
  return file_;
}

std::string YamlMap::KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlMap::Fail(const std::string& key, const std::string& problem) const {
  YAML::Node n = node_[key];
  const std::string where = (n && n.IsDefined()) ? Where(n) : Where(node_);
  throw InputError(where + ": key '" + KeyPath(key) + "': " + problem);
}

bool YamlMap::Has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlMap::Get(const std::string& key) const {
  read_.insert(key);
  return node_[key];
}

double YamlMap::ToNumber(const YAML::Node& n, const std::string& key, Range range) const {
  if (!n.IsScalar()) Fail(key, "expected a number");
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (std::isnan(v)) Fail(key, "value is NaN");
  if (std::isinf(v) && !range.allow_infinite) Fail(key, "value must be finite");
  if (!range.Contains(v)) {
    std::ostringstream os;
    os << "value " << v << " is outside " << range.Describe();
    Fail(key, os.str());
  }
  return v;
}

double YamlMap::Number(const std::string& key, std::optional<double> def, Range range) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) Fail(key, "missing required key");
    return *def;
  }
  return ToNumber(n, key, range);
}

long long YamlMap::Integer(const std::string& key, std::optional<long long> def, Range range) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) Fail(key, "missing required key");
    return *def;
  }
  if (!n.IsScalar()) Fail(key, "expected an integer");
  long long v;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer, got '" + n.Scalar() + "'");
  }
  if (!range.Contains(static_cast<double>(v))) {
    Fail(key, "value " + std::to_string(v) + " is outside " + range.Describe());
  }
  return v;
}

std::vector<double> YamlMap::Numbers(const std::string& key, size_t expected_size, Range range) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  if (expected_size && n.size() != expected_size)
    Fail(key, "expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(n.size()));
  std::vector<double> out;
  out.reserve(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    if (!e.IsScalar()) Fail(key, "element " + std::to_string(i) + " is not a number");
    double v;
    try {
      v = e.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "element " + std::to_string(i) + " is not a number: '" + e.Scalar() + "'");
    }
    if (!range.Contains(v)) {
      std::ostringstream os;
      os << "element " << i << " = " << v << " is "
         << (std::isfinite(v) ? "outside " + range.Describe() : std::string("not finite"));
      Fail(key, os.str());
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::vector<double>> YamlMap::NumberRows(const std::string& key, size_t rows, size_t cols) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsSequence()) Fail(key, "expected a list of " + std::to_string(rows) + " rows");
  if (n.size() != rows) Fail(key, "expected " + std::to_string(rows) + " rows, got " + std::to_string(n.size()));
  std::vector<std::vector<double>> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node r = n[i];
    if (!r.IsSequence() || r.size() != cols)
      Fail(key, "row " + std::to_string(i) + " must have " + std::to_string(cols) + " numbers");
    std::vector<double> row;
    for (size_t j = 0; j < cols; ++j) {
      double v;
      try {
        v = r[j].as<double>();
      } catch (const YAML::Exception&) {
        Fail(key, "row " + std::to_string(i) + " element " + std::to_string(j) + " is not a number");
      }
      if (!std::isfinite(v)) Fail(key, "row " + std::to_string(i) + " element " + std::to_string(j) + " is not finite");
      row.push_back(v);
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::string YamlMap::String(const std::string& key, std::optional<std::string> def) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) Fail(key, "missing required key");
    return *def;
  }
  if (!n.IsScalar()) Fail(key, "expected a string");
  return n.Scalar();
}

std::vector<std::string> YamlMap::Strings(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsSequence()) Fail(key, "expected a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) Fail(key, "element " + std::to_string(i) + " is not a string");
    out.push_back(n[i].Scalar());
  }
  return out;
}

bool YamlMap::Bool(const std::string& key, std::optional<bool> def) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (!def) Fail(key, "missing required key");
    return *def;
  }
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
}

YamlMap YamlMap::Map(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsMap()) Fail(key, "expected a mapping of keys");
  return YamlMap(n, file_, KeyPath(key));
}

YamlMap YamlMap::MapOrEmpty(const std::string& key) {
  if (Has(key)) return Map(key);
  (void)Raw(key);
  return YamlMap(YAML::Node(YAML::NodeType::Map), file_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  if (!n.IsSequence()) Fail(key, "expected a list");
  std::vector<YamlMap> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) Fail(key, "element " + std::to_string(i) + " must be a mapping");
    out.emplace_back(n[i], file_, KeyPath(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(KeyText(kv.first, file_, path_));
  return keys;
}

YAML::Node YamlMap::Raw(const std::string& key) { return Get(key); }

void YamlMap::Finish() const {
  for (const auto& kv : node_) {
    const std::string k = KeyText(kv.first, file_, path_);
    if (!read_.count(k)) throw InputError(Where(kv.first) + ": key '" + KeyPath(k) + "': unknown key");
  }
}

void YamlMap::RequireExactly(const std::vector<std::string>& keys) const {
  const std::set<std::string> allowed(keys.begin(), keys.end());
  for (const auto& kv : node_) {
    const std::string k = KeyText(kv.first, file_, path_);
    if (!allowed.count(k)) throw InputError(Where(kv.first) + ": key '" + KeyPath(k) + "': unknown key");
  }
  for (const auto& k : keys)
    if (!node_[k].IsDefined()) Fail(k, "missing required key");
}

std::string ResolveRelative(const std::string& path, const std::string& relative_to_file) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(relative_to_file).parent_path() / p).lexically_normal().string();
}

}  // namespace cybercue::io
