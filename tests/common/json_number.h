#pragma once
// The number after `"key": ` in a JSON text that cybercue wrote (timing
// JSON, omct/criterion output), searched from offset `from`: for tests that
// check one value and need no JSON parser. Fails the test, and returns NaN,
// when the key is absent; a value that is not a number throws (std::stod),
// which GoogleTest reports as a failure too.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace cybercue::testing {

inline double JsonNumber(const std::string& text, const std::string& key, size_t from = 0) {
  const std::string k = "\"" + key + "\": ";
  const size_t at = text.find(k, from);
  EXPECT_NE(at, std::string::npos) << key << " in " << text;
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + k.size()));
}

}  // namespace cybercue::testing
