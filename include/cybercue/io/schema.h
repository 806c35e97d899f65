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
// Keys are dotted paths below the file's root ("training.min_runs"; an
// element of a list of maps is "conditions[].name", a map keyed by names
// "washouts.<condition>"); Read takes the map of one level and the prefix of
// its keys, so a loader reads a nested map where its cross-checks need it, and
// ReadKey reads one field (one the loader requires only in some files).
//
// Typed fields land in T, or in one of More: a struct the loader fills per
// element of a list (Schema<Plan, ConditionSettings>: each condition's map).
// Number<double, U>(...) declares a field of U, and Read(map, prefix, u) reads
// the fields of u's type only.
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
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

template <class T, class... More>
class Schema {
  template <class U>
  using Reader = std::function<void(YamlMap&, const std::string&, U&)>;
  template <class U>
  static constexpr bool kTarget = std::is_same_v<U, T> || (std::is_same_v<U, More> || ...);
  // The ref's type names its target U (T unless given), not deduced from a lambda.
  template <class Num, class U>
  using Ref = std::type_identity_t<std::function<Num&(U&)>>;

 public:
  template <class Num, class U = T>
  Schema& Number(std::string key, Ref<Num, U> ref, std::string unit, std::optional<double> def, Range range,
                 std::string help) {
    static_assert(kTarget<U>, "a schema's field lands in one of its target types");
    Add({std::move(key), "number", std::move(unit), def ? SchemaNumber(*def) : "required", SchemaRange(range),
         std::move(help)},
        Reader<U>([ref, def, range](YamlMap& m, const std::string& leaf, U& out) {
          ref(out) = static_cast<Num>(m.Number(leaf, def, range));
        }));
    return *this;
  }
  template <class Int, class U = T>
  Schema& Integer(std::string key, Ref<Int, U> ref, std::optional<long long> def, Range range, std::string help) {
    static_assert(kTarget<U>, "a schema's field lands in one of its target types");
    Add({std::move(key), "integer", "", def ? std::to_string(*def) : "required", SchemaRange(range), std::move(help)},
        Reader<U>([ref, def, range](YamlMap& m, const std::string& leaf, U& out) {
          ref(out) = static_cast<Int>(m.Integer(leaf, def, range));
        }));
    return *this;
  }
  template <class U = T>
  Schema& Bool(std::string key, Ref<bool, U> ref, std::optional<bool> def, std::string help) {
    static_assert(kTarget<U>, "a schema's field lands in one of its target types");
    Add({std::move(key), "bool", "", def ? (*def ? "true" : "false") : "required", "", std::move(help)},
        Reader<U>([ref, def](YamlMap& m, const std::string& leaf, U& out) { ref(out) = m.Bool(leaf, def); }));
    return *this;
  }
  // Listed and documented; read by the loader's own code.
  Schema& Declared(SchemaField f) {
    Add(std::move(f), Reader<T>{});
    return *this;
  }
  // The default column of the field just declared, in words: for a typed
  // field the loader requires only in some files (read there with ReadKey).
  Schema& DefaultWords(std::string words) {
    entries_.back().field.def = std::move(words);
    return *this;
  }

  // Reads every typed field of out's type whose key is `prefix` + a key of
  // this map (no further dot), in declaration order, into out.
  template <class U>
  void Read(YamlMap& map, const std::string& prefix, U& out) const {
    for (const auto& e : entries_) {
      const Reader<U>* read = std::get_if<Reader<U>>(&e.read);
      if (!read || !*read || e.field.key.rfind(prefix, 0) != 0) continue;
      const std::string leaf = e.field.key.substr(prefix.size());
      if (leaf.find('.') != std::string::npos) continue;
      (*read)(map, leaf, out);
    }
  }
  // Reads the typed field `key` (its full dotted key) from map, the map of
  // its level, into out. A key that is not a typed field of out's type is the
  // loader's mistake (std::logic_error).
  template <class U>
  void ReadKey(YamlMap& map, const std::string& key, U& out) const {
    for (const auto& e : entries_) {
      if (e.field.key != key) continue;
      const Reader<U>* read = std::get_if<Reader<U>>(&e.read);
      if (!read || !*read) break;
      const size_t dot = key.rfind('.');
      (*read)(map, dot == std::string::npos ? key : key.substr(dot + 1), out);
      return;
    }
    throw std::logic_error("Schema::ReadKey: '" + key + "' is not a typed field of this target");
  }
  std::vector<SchemaField> Fields() const {
    std::vector<SchemaField> f;
    for (const auto& e : entries_) f.push_back(e.field);
    return f;
  }
  std::string MarkdownTable() const { return SchemaMarkdownTable(Fields()); }

 private:
  using AnyReader = std::variant<Reader<T>, Reader<More>...>;
  struct Entry {
    SchemaField field;
    AnyReader read;  // an empty Reader<T>: Declared
  };
  void Add(SchemaField f, AnyReader read) { entries_.push_back({std::move(f), std::move(read)}); }
  std::vector<Entry> entries_;
};

}  // namespace cybercue::io
