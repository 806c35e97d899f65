// io::JsonString / io::JsonNumber against an independent JSON reader
// (yaml-cpp reads JSON's double-quoted strings and numbers: YAML 1.2 is a
// superset of JSON).
#include "cybercue/io/json.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace cybercue::io {
namespace {

std::string ReadBackString(const std::string& json) {
  return YAML::Load("{\"k\": " + json + "}")["k"].as<std::string>();
}

TEST(JsonString, EveryAsciiCharacterReadsBack) {
  for (int c = 1; c < 128; ++c) {
    const std::string s = std::string("a") + static_cast<char>(c) + "b";
    const std::string j = JsonString(s);
    EXPECT_EQ(ReadBackString(j), s) << "char " << c << " -> " << j;
    // RFC 8259: no raw control character inside a string.
    for (char ch : j) EXPECT_GE(static_cast<unsigned char>(ch), 0x20) << "char " << c;
  }
}

TEST(JsonString, ShortFormsAndQuotes) {
  EXPECT_EQ(JsonString("say \"hi\"\\"), "\"say \\\"hi\\\"\\\\\"");
  EXPECT_EQ(JsonString("\n\t\r\b\f"), "\"\\n\\t\\r\\b\\f\"");
  EXPECT_EQ(JsonString(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(JsonString(""), "\"\"");
}

TEST(JsonString, Utf8PassesThrough) {
  const std::string s = "\xc3\xa9t\xc3\xa9 \xe2\x86\x92 \xcf\x86_w";  // "été → φ_w"
  EXPECT_EQ(JsonString(s), "\"" + s + "\"");
  EXPECT_EQ(ReadBackString(JsonString(s)), s);
}

TEST(JsonString, EmbeddedNulIsEscaped) {
  const std::string s("a\0b", 3);
  EXPECT_EQ(JsonString(s), "\"a\\u0000b\"");
}

class JsonNumberRoundTrip : public ::testing::TestWithParam<double> {};

TEST_P(JsonNumberRoundTrip, ReadsBackExactly) {
  const double v = GetParam();
  const std::string j = JsonNumber(v);
  const double back = YAML::Load(j).as<double>();
  EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << j;
  EXPECT_EQ(std::strtod(j.c_str(), nullptr), v) << j;
}

INSTANTIATE_TEST_SUITE_P(Values, JsonNumberRoundTrip,
                         ::testing::Values(0.0, 1.0, -2.5, 0.1, 1.0 / 3.0, 6.02214076e23, 5e-324,
                                           std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                                           -1.2345678901234567e-89));

TEST(JsonNumber, NonFiniteIsNull) {
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
}

}  // namespace
}  // namespace cybercue::io
