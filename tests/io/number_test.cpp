// io::FormatNumber against independent readers and printf: the shortest
// format reads back bit for bit through strtod (a second parser, not
// std::from_chars), on random doubles spread over every binary exponent and
// on the edge values; General and Fixed equal glibc's printf; NaN and +-Inf
// have one spelling in every format.
#include "cybercue/io/number.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <random>
#include <string>

namespace cybercue::io {
namespace {

constexpr int kRandomDoubles = 200000;  // ~30 ms

double ReadBack(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_EQ(*end, '\0') << s;
  return v;
}

uint64_t Bits(double v) { return std::bit_cast<uint64_t>(v); }

TEST(FormatNumber, ShortestReadsBackBitForBitOnRandomDoubles) {
  std::mt19937_64 rng(20261222);
  int checked = 0;
  for (int i = 0; i < kRandomDoubles; ++i) {
    // Random bit patterns: every exponent and subnormals equally likely.
    const double v = std::bit_cast<double>(rng());
    if (!std::isfinite(v) || v == 0.0) continue;
    const std::string s = FormatNumber(v);
    ASSERT_EQ(Bits(ReadBack(s)), Bits(v)) << s;
    ++checked;
  }
  EXPECT_GT(checked, kRandomDoubles * 9 / 10);
}

TEST(FormatNumber, ShortestReadsBackOnEdgeValues) {
  using L = std::numeric_limits<double>;
  for (double v : {L::min(), L::max(), L::lowest(), L::denorm_min(), -L::denorm_min(), L::epsilon(), 0.1, 1.0 / 3.0,
                   0.01, 90.0 - 81.92, 1e23, 5e-324, 2.2250738585072009e-308}) {
    const std::string s = FormatNumber(v);
    EXPECT_EQ(Bits(ReadBack(s)), Bits(v)) << s;
  }
}

TEST(FormatNumber, ShortestIsShortest) {
  // The decimal a person would write, not %.17g's 0.10000000000000001.
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(0.01), "0.01");
  EXPECT_EQ(FormatNumber(2.0), "2");
  EXPECT_EQ(FormatNumber(-1.5), "-1.5");
  EXPECT_EQ(FormatNumber(1e300), "1e+300");
  // Whatever %.17g prints, the shortest text is never longer and reads back the same.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int i = 0; i < 1000; ++i) {
    const double v = u(rng);
    char g17[40];
    std::snprintf(g17, sizeof g17, "%.17g", v);
    EXPECT_LE(FormatNumber(v).size(), std::string(g17).size()) << v;
  }
}

TEST(FormatNumber, NegativeZero) {
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(0.0), "0");
  // printf's formats keep printf's sign.
  EXPECT_EQ(FormatNumber(-0.0, General(6)), "-0");
  EXPECT_EQ(FormatNumber(-0.0, Fixed(3)), "-0.000");
}

TEST(FormatNumber, NonFiniteSpelling) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double neg_nan = -nan;  // sign bit set, as x86 arithmetic makes it (0 * inf)
  ASSERT_TRUE(std::signbit(neg_nan));
  for (NumberFormat f : {kShortest, General(6), General(10), Fixed(0), Fixed(3)}) {
    EXPECT_EQ(FormatNumber(nan, f), "nan");
    EXPECT_EQ(FormatNumber(neg_nan, f), "nan");
    EXPECT_EQ(FormatNumber(inf, f), "inf");
    EXPECT_EQ(FormatNumber(-inf, f), "-inf");
  }
  EXPECT_EQ(FormatNumber(nan, kShortestOrNull), "null");
  EXPECT_EQ(FormatNumber(-inf, kShortestOrNull), "null");
  EXPECT_EQ(FormatNumber(1.25, kShortestOrNull), "1.25");
  EXPECT_EQ(FormatNumber(inf, Fixed(3, "–")), "–");
  EXPECT_EQ(FormatNumber(2.0, Fixed(3, "–")), "2.000");
}

struct PrintfCase {
  const char* printf_format;
  NumberFormat format;
};

void PrintTo(const PrintfCase& c, std::ostream* os) { *os << c.printf_format; }

class PrintfFormats : public ::testing::TestWithParam<PrintfCase> {};

TEST_P(PrintfFormats, EqualPrintf) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> exp10(-12, 12);
  for (int i = 0; i < 2000; ++i) {
    const double v = mant(rng) * std::pow(10.0, exp10(rng));
    char want[128];
    std::snprintf(want, sizeof want, GetParam().printf_format, v);
    ASSERT_EQ(FormatNumber(v, GetParam().format), want) << v;
  }
}

INSTANTIATE_TEST_SUITE_P(Number, PrintfFormats,
                         ::testing::Values(PrintfCase{"%g", General(6)}, PrintfCase{"%.4g", General(4)},
                                           PrintfCase{"%.9g", General(9)}, PrintfCase{"%.10g", General(10)},
                                           PrintfCase{"%.0f", Fixed(0)}, PrintfCase{"%.2f", Fixed(2)},
                                           PrintfCase{"%.3f", Fixed(3)}),
                         [](const auto& info) {
                           std::string n = info.param.printf_format + 1;  // "%.10g" -> "_10g"
                           for (char& c : n)
                             if (c == '.') c = '_';
                           return "pct" + n;
                         });

TEST(FormatNumber, FixedOfALargeValueIsWhole) {
  // %.3f of 1e300 is 305 characters: longer than the formatter's stack buffer.
  char want[400];
  std::snprintf(want, sizeof want, "%.3f", 1e300);
  EXPECT_EQ(FormatNumber(1e300, Fixed(3)), want);
  EXPECT_EQ(FormatNumber(-1e300, Fixed(3)).size(), std::string(want).size() + 1);
}

}  // namespace
}  // namespace cybercue::io
