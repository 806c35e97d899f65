#pragma once
// The unit constants, defined once. cybercue is SI inside (rad, m, s);
// degrees appear only at the user-facing edges (run files, flags, reports),
// which convert with these. kNaN is the missing value (a statistic of no
// data, a field a file leaves empty).
#include <limits>
#include <numbers>

namespace cybercue {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;  // rad per deg
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;  // deg per rad
inline constexpr double kGravity = 9.80665;                    // m/s^2, standard gravity (ISO 80000-3)
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace cybercue
