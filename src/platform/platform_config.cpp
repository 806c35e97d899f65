#include "cybercue/platform/platform_config.h"

#include <cmath>

#include "cybercue/error.h"

namespace cybercue::platform {
namespace {

std::string ParamProblem(const PlatformConfig& c, std::string* key) {
  auto fail = [&](const char* k, const std::string& why) {
    *key = k;
    return why;
  };
  if (!(c.limiter.knee > 0.0 && c.limiter.knee < 1.0)) return fail("limiter.knee", "must be in (0, 1)");
  if (!(c.ramp.leg_speed > 0.0 && c.ramp.leg_speed <= c.geometry.leg_speed_max))
    return fail("engage.leg_speed", "must be in (0, leg_speed_max]");
  if (!(std::isfinite(c.ramp.min_duration_s) && c.ramp.min_duration_s >= 0.0))
    return fail("engage.min_duration_s", "must be finite and >= 0");
  const auto& m = c.motion_model;
  if (!(std::isfinite(m.bandwidth_hz) && m.bandwidth_hz > 0.0))
    return fail("motion_model.bandwidth_hz", "must be finite and > 0");
  if (!(std::isfinite(m.damping) && m.damping > 0.0)) return fail("motion_model.damping", "must be finite and > 0");
  if (!(std::isfinite(m.delay_s) && m.delay_s >= 0.0 && m.delay_s <= 1.0))
    return fail("motion_model.delay_s", "must be in [0, 1] s");
  return {};
}

}  // namespace

void ValidatePlatformConfig(const PlatformConfig& c) {
  std::string key;
  std::string problem = GeometryProblem(c.geometry, &key);
  if (problem.empty()) problem = ParamProblem(c, &key);
  if (!problem.empty()) throw InputError(c.geometry.source + ": key '" + key + "': " + problem);
}

void RequireDriverLimits(const PlatformConfig& c, const std::string& driver) {
  const char* missing = !c.limits.has_envelope ? "envelope" : !c.limits.has_velocity ? "velocity_max" : nullptr;
  if (missing)
    throw InputError(c.geometry.source + ": " + driver + " needs the platform file's '" + missing +
                     "' section (the base's pose envelope and pose-rate limits; see "
                     "config/platform/moog-6dof2000e.yaml)");
}

}  // namespace cybercue::platform
