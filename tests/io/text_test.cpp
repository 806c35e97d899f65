// The shared text helpers: Join's separators, Hex64's fixed width against
// printf's, and ShellQuote read back by a real POSIX shell.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "cybercue/io/text.h"

namespace cybercue::io {
namespace {

TEST(Join, SeparatesOnlyBetweenItems) {
  EXPECT_EQ(Join({}), "");
  EXPECT_EQ(Join({"a"}), "a");
  EXPECT_EQ(Join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(Join({"a", "b"}, "; "), "a; b");
  EXPECT_EQ(Join({"", "b"}), ", b");  // an empty item keeps its place
}

TEST(Hex64, SixteenLowerCaseDigitsOfTheUnsignedValue) {
  EXPECT_EQ(Hex64(0), "0000000000000000");
  EXPECT_EQ(Hex64(0xDEADBEEFull), "00000000deadbeef");
  EXPECT_EQ(Hex64(UINT64_MAX), "ffffffffffffffff");
  const int64_t negative = -2;  // ids are int64: their bits, as the manifest writes them
  EXPECT_EQ(Hex64(static_cast<uint64_t>(negative)), "fffffffffffffffe");
}

// The quoted word, echoed by /bin/sh, is the word itself.
TEST(ShellQuote, ShellReadsBackTheSameWord) {
  for (const std::string w : {"plain", "with space", "it's", "'", "$HOME `x` \"q\" \\ *"}) {
    const std::string cmd = "printf '%s' " + ShellQuote(w);
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[256];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ASSERT_EQ(pclose(p), 0) << cmd;
    EXPECT_EQ(out, w) << cmd;
  }
}

}  // namespace
}  // namespace cybercue::io
