// Williams designs: checked against the defining properties of a balanced
// Latin square (each condition once per row and per column; each ordered
// pair of adjacent conditions equally often), not against stored squares.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <utility>

#include "cybercue/error.h"
#include "cybercue/session/latin_square.h"
#include "cybercue/session/protocol.h"
#include "cybercue/session/session.h"

namespace cybercue::session {
namespace {

class WilliamsTest : public ::testing::TestWithParam<int> {};

TEST_P(WilliamsTest, EachConditionOncePerRowAndColumnPerBlock) {
  const int n = GetParam();
  const auto sq = WilliamsSquare(n);
  const size_t rows = n % 2 == 0 ? n : 2 * n;
  ASSERT_EQ(sq.size(), rows);
  for (const auto& row : sq) {
    ASSERT_EQ(row.size(), static_cast<size_t>(n));
    std::set<int> s(row.begin(), row.end());
    EXPECT_EQ(s.size(), static_cast<size_t>(n)) << "a row repeats a condition";
    EXPECT_EQ(*s.begin(), 0);
    EXPECT_EQ(*s.rbegin(), n - 1);
  }
  // Each block of n rows is a Latin square: every column holds each condition once.
  for (size_t block = 0; block < rows / n; ++block)
    for (int col = 0; col < n; ++col) {
      std::set<int> s;
      for (int r = 0; r < n; ++r) s.insert(sq[block * n + r][col]);
      EXPECT_EQ(s.size(), static_cast<size_t>(n)) << "block " << block << " column " << col;
    }
}

TEST_P(WilliamsTest, AdjacentOrderedPairsAreBalanced) {
  const int n = GetParam();
  const auto sq = WilliamsSquare(n);
  std::map<std::pair<int, int>, int> count;
  for (const auto& row : sq)
    for (int j = 0; j + 1 < n; ++j) ++count[std::make_pair(row[j], row[j + 1])];
  // Every ordered pair (a, b), a != b: once over the n rows of an even n,
  // twice over the 2n rows of an odd n.
  const int expected = n % 2 == 0 ? 1 : 2;
  EXPECT_EQ(count.size(), static_cast<size_t>(n * (n - 1)));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      if (a != b) EXPECT_EQ(count[std::make_pair(a, b)], expected) << a << " then " << b;
}

TEST_P(WilliamsTest, FirstRowIsTheStandardConstruction) {
  // 0, 1, n-1, 2, n-2, ...: written out independently of the generator.
  const int n = GetParam();
  std::vector<int> want;
  for (int j = 0; j < n; ++j) want.push_back(j == 0 ? 0 : (j % 2 == 1 ? (j + 1) / 2 : n - j / 2));
  EXPECT_EQ(WilliamsSquare(n)[0], want);
  // Row r adds r mod n.
  const auto sq = WilliamsSquare(n);
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < n; ++j) EXPECT_EQ(sq[r][j], (want[j] + r) % n);
}

TEST_P(WilliamsTest, SubjectIndexWrapsAround) {
  const int n = GetParam();
  const int rows = n % 2 == 0 ? n : 2 * n;
  for (int i = 0; i < rows; ++i) EXPECT_EQ(WilliamsRow(n, i), WilliamsRow(n, i + rows));
}

INSTANTIATE_TEST_SUITE_P(N, WilliamsTest, ::testing::Values(2, 3, 4, 5, 6, 7, 8));

TEST(Williams, FourConditionsOfTheSeed) {
  // The 4x4 Williams square, written out by hand from the construction.
  const std::vector<std::vector<int>> want = {{0, 1, 3, 2}, {1, 2, 0, 3}, {2, 3, 1, 0}, {3, 0, 2, 1}};
  EXPECT_EQ(WilliamsSquare(4), want);
}

TEST(Williams, RejectsEmpty) { EXPECT_THROW(WilliamsSquare(0), InputError); }

TEST(SubjectOrder, ProtocolOrderOverridesTheSquare) {
  Protocol p;
  p.conditions = {"a", "b", "c", "d"};
  EXPECT_EQ(SubjectOrder(p, 1), (std::vector<std::string>{"b", "c", "a", "d"}));
  p.order = {"d", "c", "b", "a"};
  EXPECT_EQ(SubjectOrder(p, 1), p.order);
}

}  // namespace
}  // namespace cybercue::session
