#pragma once
// A config file's keys declared once: each field's key, type, unit, default,
// range and meaning. The loader reads its typed fields through Read (type,
// default and range checked there, every error one line as YamlMap gives it),
// and the docs' key table is MarkdownTable's output, checked by a test against
// the doc, so the loader, the docs and the list cannot drift apart.
//
// A field whose reading needs more than a type and a range (a list checked
// against another file, a path resolved against a command-line override) is
// declared with Declared: listed and documented here, read by the loader's
// own code.
//
// Keys are dotted paths below the file's root ("training.min_runs"); Read
// takes the map of one level and the prefix of its keys, so a loader reads a
// nested map where its cross-checks need it.
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/io/yaml_reader.h"

namespace cybercue::io {

// One row of a schema's docs table.
struct SchemaField {
  std::string key;    // dotted path
  std::string type;   // "number", "integer", "bool", or a declared field's own words
  std::string unit;   // "s", "" for none
  std::string def;    // the default as written in a file; "required" or "none" when there is none
  std::string range;  // "[0, 3600]", "(0, 3600]", or a declared field's own words
  std::string help;   // what it means
};

// The markdown table | key | type, unit | default | range | meaning | of the fields.
std::string SchemaMarkdownTable(const std::vector<SchemaField>& fields);
// A number as a default is written in the table (%g).
std::string SchemaNumber(double v);
// A range as the table writes it: "[0, 3600]", "(0, 3600]", ">= 1", "> 0", or "" for any value.
std::string SchemaRange(const Range& r);

template <class T>
class Schema {
 public:
  template <class Num>
  Schema& Number(std::string key, std::function<Num&(T&)> ref, std::string unit, std::optional<double> def, Range range,
                 std::string help) {
    Add({std::move(key), "number", std::move(unit), def ? SchemaNumber(*def) : "required", SchemaRange(range),
         std::move(help)},
        [ref, def, range](YamlMap& m, const std::string& leaf, T& out) {
          ref(out) = static_cast<Num>(m.Number(leaf, def, range));
        });
    return *this;
  }
  template <class Int>
  Schema& Integer(std::string key, std::function<Int&(T&)> ref, std::optional<long long> def, Range range,
                  std::string help) {
    Add({std::move(key), "integer", "", def ? std::to_string(*def) : "required", SchemaRange(range), std::move(help)},
        [ref, def, range](YamlMap& m, const std::string& leaf, T& out) {
          ref(out) = static_cast<Int>(m.Integer(leaf, def, range));
        });
    return *this;
  }
  Schema& Bool(std::string key, std::function<bool&(T&)> ref, std::optional<bool> def, std::string help) {
    Add({std::move(key), "bool", "", def ? (*def ? "true" : "false") : "required", "", std::move(help)},
        [ref, def](YamlMap& m, const std::string& leaf, T& out) { ref(out) = m.Bool(leaf, def); });
    return *this;
  }
  // Listed and documented; read by the loader's own code.
  Schema& Declared(SchemaField f) {
    Add(std::move(f), nullptr);
    return *this;
  }

  // Reads every typed field whose key is `prefix` + a key of this map (no
  // further dot), in declaration order, into out.
  void Read(YamlMap& map, const std::string& prefix, T& out) const {
    for (const auto& e : entries_) {
      if (!e.read || e.field.key.rfind(prefix, 0) != 0) continue;
      const std::string leaf = e.field.key.substr(prefix.size());
      if (leaf.find('.') != std::string::npos) continue;
      e.read(map, leaf, out);
    }
  }
  std::vector<SchemaField> Fields() const {
    std::vector<SchemaField> f;
    for (const auto& e : entries_) f.push_back(e.field);
    return f;
  }
  std::string MarkdownTable() const { return SchemaMarkdownTable(Fields()); }

 private:
  struct Entry {
    SchemaField field;
    std::function<void(YamlMap&, const std::string&, T&)> read;  // null: Declared
  };
  void Add(SchemaField f, std::function<void(YamlMap&, const std::string&, T&)> read) {
    entries_.push_back({std::move(f), std::move(read)});
  }
  std::vector<Entry> entries_;
};

}  // namespace cybercue::io
