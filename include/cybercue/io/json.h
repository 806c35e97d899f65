#pragma once
// The one JSON text writer of cybercue's result files (identify --out,
// experiment, omct, loop, host timing): strings escaped per RFC 8259 and
// numbers as shortest round-trip decimals, so that a reader gets back the
// exact string and the exact double.
#include <string>
#include <string_view>

namespace cybercue::io {

// "..." with '"', '\\' and every control character below 0x20 escaped
// (\b \f \n \r \t, others as \u00XX). Bytes >= 0x80 pass through: UTF-8 text
// stays UTF-8, which JSON allows.
std::string JsonString(std::string_view s);

// The shortest decimal that reads back as v (FormatDouble of csv.h); null for
// NaN and +-Inf, which JSON cannot represent.
std::string JsonNumber(double v);

}  // namespace cybercue::io
