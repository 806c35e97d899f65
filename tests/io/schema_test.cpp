// io::Schema alone, on a small struct: a typed field is read with its type,
// default and range (the error one line naming the key), a nested field
// through its prefix, a declared field is left to the loader's own code (so an
// unread one is still an unknown key), and the table is what it declares.
#include <gtest/gtest.h>

#include <string>

#include "cybercue/error.h"
#include "cybercue/io/schema.h"

namespace cybercue::io {
namespace {

struct Toy {
  double run_s = 0;
  int runs = 0;
  bool blind = false;
  double inner = 0;
};

Schema<Toy> ToySchema() {
  Schema<Toy> s;
  s.Number<double>(
      "run_s", [](Toy& t) -> double& { return t.run_s; }, "s", 5.0, Range{0.0, 10.0, true, false}, "run length");
  s.Integer<int>(
      "runs", [](Toy& t) -> int& { return t.runs; }, {}, Range::Closed(1, 9), "runs");
  s.Bool(
      "blind", [](Toy& t) -> bool& { return t.blind; }, false, "blind");
  s.Declared({"name", "string", "", "required", "", "read by the loader"});
  s.Number<double>(
      "sub.inner", [](Toy& t) -> double& { return t.inner; }, "m", {}, Range::NonNegative(), "nested");
  return s;
}

TEST(Schema, ReadsTypedFieldsWithDefaultsAndNestedByPrefix) {
  YamlMap m = YamlMap::FromString("runs: 3\nname: x\nsub: {inner: 0.5}\n", "t.yaml");
  Toy t;
  const Schema<Toy> s = ToySchema();
  s.Read(m, "", t);
  YamlMap sub = m.Map("sub");
  s.Read(sub, "sub.", t);
  (void)m.String("name");
  sub.Finish();
  m.Finish();
  EXPECT_EQ(t.run_s, 5.0);  // the declared default
  EXPECT_EQ(t.runs, 3);
  EXPECT_FALSE(t.blind);
  EXPECT_EQ(t.inner, 0.5);
}

TEST(Schema, OutOfRangeIsOneLineNamingTheKey) {
  YamlMap m = YamlMap::FromString("runs: 3\nrun_s: 10.5\n", "t.yaml");
  Toy t;
  try {
    ToySchema().Read(m, "", t);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("t.yaml:2: key 'run_s'"), std::string::npos) << w;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
}

TEST(Schema, ARequiredFieldMissingIsAnError) {
  YamlMap m = YamlMap::FromString("run_s: 1\n", "t.yaml");
  Toy t;
  EXPECT_THROW(ToySchema().Read(m, "", t), InputError);
}

TEST(Schema, ADeclaredFieldIsLeftToTheLoader) {
  YamlMap m = YamlMap::FromString("runs: 3\nname: x\n", "t.yaml");
  Toy t;
  ToySchema().Read(m, "", t);
  EXPECT_THROW(m.Finish(), InputError);  // `name` was not read by anyone
}

TEST(Schema, TableListsEveryFieldInOrder) {
  const std::string want =
      "| key | type, unit | default | range | meaning |\n|---|---|---|---|---|\n"
      "| `run_s` | number, s | 5 | (0, 10] | run length |\n"
      "| `runs` | integer | required | [1, 9] | runs |\n"
      "| `blind` | bool | false |  | blind |\n"
      "| `name` | string | required |  | read by the loader |\n"
      "| `sub.inner` | number, m | required | >= 0 | nested |\n";
  EXPECT_EQ(ToySchema().MarkdownTable(), want);
}

}  // namespace
}  // namespace cybercue::io
