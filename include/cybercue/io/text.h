#pragma once
// Small text helpers shared by the loaders, reports and commands, defined once.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace cybercue::io {

// items joined with sep between them ("a, b, c"; an empty item keeps its
// place: ", b"); "" for none.
inline std::string Join(const std::vector<std::string>& items, std::string_view sep = ", ") {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += sep;
    s += items[i];
  }
  return s;
}

// A 64-bit value as 16 lower-case hex digits (hashes, ids: JSON readers lose
// a 64-bit integer's low bits in a double).
inline std::string Hex64(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// s in single quotes for a POSIX shell (a ' inside as '\''), so a written
// command line reproduces the run with any path.
inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

}  // namespace cybercue::io
