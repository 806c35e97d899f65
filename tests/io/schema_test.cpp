// io::Schema alone, on a small struct: a typed field is read with its type,
// default and range (the error one line naming the key), a nested field
// through its prefix, a declared field is left to the loader's own code (so an
// unread one is still an unknown key), and the table is what it declares. A
// schema of two targets reads each struct's fields into it alone; ReadKey
// reads one field; DefaultWords sets the table's default column.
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

// Two targets: the file's struct and one filled per element of a list.
struct Item {
  double weight = 0;
  bool on = false;
};

Schema<Toy, Item> TwoTargets() {
  Schema<Toy, Item> s;
  s.Integer<int>(
       "runs", [](Toy& t) -> int& { return t.runs; }, {}, Range::Closed(1, 9), "runs")
      .DefaultWords("required with `items`");
  s.Declared({"items", "list of maps", "", "none", "", "the items"});
  s.Number<double, Item>(
      "items[].weight", [](Item& i) -> double& { return i.weight; }, "kg", 2.0, Range::Positive(), "weight");
  s.Bool<Item>(
      "items[].on", [](Item& i) -> bool& { return i.on; }, true, "on");
  s.Number<double>(
      "run_s", [](Toy& t) -> double& { return t.run_s; }, "s", 5.0, Range::Positive(), "run length");
  return s;
}

TEST(Schema, EachTargetGetsItsOwnFields) {
  const Schema<Toy, Item> s = TwoTargets();
  YamlMap m = YamlMap::FromString("runs: 4\nitems: [{weight: 3}, {on: false}]\n", "t.yaml");
  Toy t;
  s.Read(m, "", t);  // runs and run_s, not the items' fields
  EXPECT_EQ(t.runs, 4);
  EXPECT_EQ(t.run_s, 5.0);
  std::vector<YamlMap> items = m.MapList("items");
  ASSERT_EQ(items.size(), 2u);
  std::vector<Item> got(2);
  for (size_t k = 0; k < 2; ++k) {
    s.Read(items[k], "items[].", got[k]);
    items[k].Finish();
  }
  m.Finish();
  EXPECT_EQ(got[0].weight, 3.0);
  EXPECT_TRUE(got[0].on);
  EXPECT_EQ(got[1].weight, 2.0);  // the declared default
  EXPECT_FALSE(got[1].on);
}

TEST(Schema, AnItemFieldOutOfRangeNamesItsElement) {
  YamlMap m = YamlMap::FromString("items: [{weight: 1}, {weight: 0}]\n", "t.yaml");
  std::vector<YamlMap> items = m.MapList("items");
  Item i;
  TwoTargets().Read(items[0], "items[].", i);
  try {
    TwoTargets().Read(items[1], "items[].", i);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'items[1].weight'"), std::string::npos) << e.what();
  }
}

TEST(Schema, ReadKeyReadsOneField) {
  const Schema<Toy, Item> s = TwoTargets();
  YamlMap m = YamlMap::FromString("run_s: 2\n", "t.yaml");
  Toy t;
  s.ReadKey(m, "run_s", t);  // runs, required, is not read
  m.Finish();
  EXPECT_EQ(t.run_s, 2.0);
  EXPECT_EQ(t.runs, 0);
  YamlMap n = YamlMap::FromString("weight: 7\n", "t.yaml");
  Item i;
  s.ReadKey(n, "items[].weight", i);
  EXPECT_EQ(i.weight, 7.0);
  EXPECT_THROW(s.ReadKey(m, "items", t), std::logic_error);           // declared, not typed
  EXPECT_THROW(s.ReadKey(m, "nowhere", t), std::logic_error);         // not declared
  EXPECT_THROW(s.ReadKey(m, "items[].weight", t), std::logic_error);  // another target's
}

TEST(Schema, DefaultWordsAndTargetsInTheTable) {
  const std::string want =
      "| key | type, unit | default | range | meaning |\n|---|---|---|---|---|\n"
      "| `runs` | integer | required with `items` | [1, 9] | runs |\n"
      "| `items` | list of maps | none |  | the items |\n"
      "| `items[].weight` | number, kg | 2 | > 0 | weight |\n"
      "| `items[].on` | bool | true |  | on |\n"
      "| `run_s` | number, s | 5 | > 0 | run length |\n";
  EXPECT_EQ(TwoTargets().MarkdownTable(), want);
}

}  // namespace
}  // namespace cybercue::io
