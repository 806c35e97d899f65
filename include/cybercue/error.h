#pragma once
// One exception type for every user-facing input error. Its message is a single
// line that names the file, key or line and what is wrong; the CLI prints it
// verbatim and exits non-zero.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cybercue {

// The message with every control character (bytes 0x00-0x1f and 0x7f) written
// as \xNN. Messages quote the input (a parser's error naming the offending
// byte, a key or value with a newline in it), so the one-line rule cannot rest
// on each throw site: the fuzzers found five loaders that broke it.
inline std::string OneLineMessage(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out.push_back(c);
    }
  }
  return out;
}

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(OneLineMessage(what)) {}
};

}  // namespace cybercue
