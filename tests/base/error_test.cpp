// InputError's one-line rule (error.h), independent of any loader: every
// control character of the message is written as \xNN, every other byte kept.
#include <string>

#include <gtest/gtest.h>

#include "cybercue/error.h"

namespace cybercue {
namespace {

TEST(InputError, ControlCharactersAreEscapedAndTheRestKept) {
  std::string raw = "file.yaml:3: key 'a";
  for (int c = 0; c < 0x20; ++c) raw.push_back(static_cast<char>(c));
  raw += "\x7f' \xc3\xa9 ~";  // DEL, then UTF-8 and printable ASCII are kept
  const std::string m = InputError(raw).what();
  std::string expected = "file.yaml:3: key 'a";
  for (int c = 0; c < 0x20; ++c) {
    char b[8];
    std::snprintf(b, sizeof b, "\\x%02x", c);
    expected += b;
  }
  expected += "\\x7f' \xc3\xa9 ~";
  EXPECT_EQ(m, expected);
  EXPECT_EQ(m.find('\n'), std::string::npos);
  EXPECT_EQ(m.find('\r'), std::string::npos);
}

TEST(InputError, PlainMessageIsUnchanged) {
  const std::string raw = "config/roll-tracking.yaml:12: key 'task.dt': value 0 is outside (0, 0.1]";
  EXPECT_EQ(std::string(InputError(raw).what()), raw);
}

}  // namespace
}  // namespace cybercue
