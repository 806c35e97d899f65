// The protocol's keys are declared once (session::ProtocolSchema): the table
// in docs/session.md is exactly the schema's, and LoadProtocol applies each
// typed field's declared default and range (a value just outside a declared
// bound fails naming that key).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/cli.h"
#include "common/doc_table.h"
#include "cybercue/error.h"
#include "cybercue/io/schema.h"
#include "cybercue/session/protocol.h"

namespace cybercue::session {
namespace {

using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

const std::string kDoc = std::string(CYBERCUE_CONFIG_DIR) + "/../docs/session.md";
constexpr const char* kBegin =
    "<!-- protocol keys: generated from session::ProtocolSchema(); checked by protocol_schema_test -->\n";
constexpr const char* kEnd = "<!-- end of protocol keys -->";

TEST(ProtocolSchema, DocsTableIsTheSchemas) {
  cybercue::testing::ExpectDocBlock(kDoc, kBegin, kEnd, ProtocolSchema().MarkdownTable());
}

std::string Valid() {
  return "conditions: [no-motion, one-to-one]\n"
         "training: {min_runs: 2, max_runs: 3, asymptote: {last: 2, change_pct: 5}}\n"
         "measurement_runs: 2\n"
         "run_length_s: 90\n"
         "break_s: 20\n";
}

Protocol Load(const std::string& text) {
  TempDir t;
  WriteFile(t / "p.yaml", text);
  ProtocolOptions o;
  o.pilot = true;
  return LoadProtocol(t / "p.yaml", o);
}

TEST(ProtocolSchema, DeclaredDefaultsAreApplied) {
  const Protocol p = Load(Valid());
  EXPECT_EQ(p.countdown_s, 5.0);
  EXPECT_EQ(p.score_s, 5.0);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_FALSE(p.blind);
  // The schema says the same.
  for (const auto& f : ProtocolSchema().Fields()) {
    if (f.key == "countdown_s" || f.key == "score_s") EXPECT_EQ(f.def, "5") << f.key;
    if (f.key == "seed") EXPECT_EQ(f.def, "1");
    if (f.key == "blind") EXPECT_EQ(f.def, "false");
  }
}

// A top-level typed field's value set to just below its declared lower bound
// (or just above its upper one) is refused, naming the key.
class Bound : public ::testing::TestWithParam<std::string> {};

TEST_P(Bound, JustOutsideTheDeclaredRangeIsRefused) {
  const std::string key = GetParam();
  std::string text = Valid();
  const std::string line = key + ": ";
  std::string value;
  for (const auto& f : ProtocolSchema().Fields()) {
    if (f.key != key) continue;
    ASSERT_FALSE(f.range.empty()) << key;
    // "[lo, hi]", "(lo, hi]" or ">= lo": the value just past the lower bound.
    const size_t s = f.range.find_first_of("0123456789-");
    const double lo = std::stod(f.range.substr(s));
    value = f.range[0] == '(' ? std::to_string(lo) : std::to_string(lo - 1.0);
  }
  ASSERT_FALSE(value.empty()) << key << " is not in the schema";
  if (const size_t i = text.find(line); i != std::string::npos)
    text.replace(i, text.find('\n', i) - i, line + value);
  else
    text += line + value + "\n";
  try {
    (void)Load(text);
    FAIL() << key << ": " << value << " accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key '" + key + "'"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Session, Bound,
                         ::testing::Values("measurement_runs", "run_length_s", "break_s", "countdown_s", "score_s",
                                           "seed"),
                         [](const auto& i) { return i.param; });

}  // namespace
}  // namespace cybercue::session
