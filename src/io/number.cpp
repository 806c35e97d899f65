#include "cybercue/io/number.h"

#include <cmath>
#include <cstdio>

#include "cybercue/io/csv.h"

namespace cybercue::io {

std::string FormatNumber(double v, NumberFormat f) {
  if (!std::isfinite(v)) {
    if (f.non_finite) return f.non_finite;
    return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  }
  char buf[64];
  if (f.style == NumberFormat::Style::kShortest) {
    const int n = FormatDouble(buf, sizeof buf, v);
    return std::string(buf, static_cast<size_t>(n));
  }
  const char* fmt = f.style == NumberFormat::Style::kGeneral ? "%.*g" : "%.*f";
  const int n = std::snprintf(buf, sizeof buf, fmt, f.digits, v);
  if (n < static_cast<int>(sizeof buf)) return std::string(buf, static_cast<size_t>(n));
  std::string big(static_cast<size_t>(n) + 1, '\0');  // %f of a large value: up to ~310 chars
  std::snprintf(big.data(), big.size(), fmt, f.digits, v);
  big.resize(static_cast<size_t>(n));
  return big;
}

}  // namespace cybercue::io
