#pragma once
// The one number formatter of cybercue's text outputs: result files, reports,
// written configs and error messages.
//
//   FormatNumber(v)               shortest decimal that reads back as exactly v
//                                 (std::to_chars; strtod(text) == v bit for bit)
//   FormatNumber(v, General(n))   printf "%.<n>g": n significant digits
//   FormatNumber(v, Fixed(n))     printf "%.<n>f": n decimals
//
// Non-finite values are spelled "nan", "inf" and "-inf" in every format (the
// sign bit of a NaN is not written: it carries no meaning, and x86 arithmetic
// sets it on the NaNs it makes), unless the format names one text for all
// three (a report's "–", JSON's null). Shortest writes -0 as "0"; General and
// Fixed keep printf's "-0" and "-0.000".
#include <string>

namespace cybercue::io {

struct NumberFormat {
  enum class Style : unsigned char { kShortest, kGeneral, kFixed };
  Style style = Style::kShortest;
  int digits = 0;                    // kGeneral: significant digits; kFixed: decimals
  const char* non_finite = nullptr;  // text for NaN and +-Inf; nullptr: nan, inf, -inf
};

inline constexpr NumberFormat kShortest{};
// Shortest, with JSON's null for NaN and +-Inf (io::JsonNumber).
inline constexpr NumberFormat kShortestOrNull{NumberFormat::Style::kShortest, 0, "null"};

constexpr NumberFormat General(int significant, const char* non_finite = nullptr) {
  return {NumberFormat::Style::kGeneral, significant, non_finite};
}
constexpr NumberFormat Fixed(int decimals, const char* non_finite = nullptr) {
  return {NumberFormat::Style::kFixed, decimals, non_finite};
}

std::string FormatNumber(double v, NumberFormat f = kShortest);

// Shortest into a caller's buffer, without allocating, is io::FormatDouble
// (csv.h): the run-file writer's primitive, which kShortest calls.

}  // namespace cybercue::io
