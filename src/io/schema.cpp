#include "cybercue/io/schema.h"

#include <cmath>

namespace cybercue::io {

std::string SchemaNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string SchemaRange(const Range& r) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo && hi)
    return std::string(r.lo_open ? "(" : "[") + SchemaNumber(r.lo) + ", " + SchemaNumber(r.hi) +
           (r.hi_open ? ")" : "]");
  if (lo) return std::string(r.lo_open ? "> " : ">= ") + SchemaNumber(r.lo);
  if (hi) return std::string(r.hi_open ? "< " : "<= ") + SchemaNumber(r.hi);
  return "";
}

std::string SchemaMarkdownTable(const std::vector<SchemaField>& fields) {
  std::string t = "| key | type, unit | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const auto& f : fields)
    t += "| `" + f.key + "` | " + f.type + (f.unit.empty() ? "" : ", " + f.unit) + " | " + f.def + " | " + f.range +
         " | " + f.help + " |\n";
  return t;
}

}  // namespace cybercue::io
