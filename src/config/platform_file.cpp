#include "cybercue/config/platform_file.h"

#include <string>

#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/units.h"

namespace cybercue::config {

using namespace platform;  // the platform types this loader fills

PlatformConfig PlatformConfigFromYaml(io::YamlMap& m) {
  PlatformConfig c;
  auto& g = c.geometry;
  g.source = m.file();
  const auto base = m.NumberRows("base_joints", 6, 3);
  const auto plat = m.NumberRows("platform_joints", 6, 3);
  for (int i = 0; i < 6; ++i) {
    g.base_joints[i] = {base[i][0], base[i][1], base[i][2]};
    g.platform_joints[i] = {plat[i][0], plat[i][1], plat[i][2]};
  }
  g.neutral_height = m.Number("neutral_height", {}, io::Range::Positive());
  {
    auto legs = m.Map("leg_length");
    g.leg_min = legs.Number("min", {}, io::Range::Positive());
    g.leg_max = legs.Number("max", {}, io::Range::Positive());
    legs.Finish();
    if (!(g.leg_min < g.leg_max))
      m.Fail("leg_length",
             "min must be < max (min " + std::to_string(g.leg_min) + " m, max " + std::to_string(g.leg_max) + " m)");
  }
  g.leg_speed_max = m.Number("leg_speed_max", {}, io::Range::Positive());
  if (m.Has("limiter")) {
    auto l = m.Map("limiter");
    c.limiter.knee = l.Number("knee", c.limiter.knee, {0.0, 1.0, true, true});
    l.Finish();
  }
  if (m.Has("engage")) {
    auto e = m.Map("engage");
    c.ramp.leg_speed = e.Number("leg_speed", c.ramp.leg_speed, io::Range::Positive());
    c.ramp.min_duration_s = e.Number("min_duration_s", c.ramp.min_duration_s, io::Range::NonNegative());
    if (c.ramp.leg_speed > g.leg_speed_max) e.Fail("leg_speed", "must not exceed leg_speed_max");
    e.Finish();
  }
  if (m.Has("motion_model")) {
    auto mm = m.Map("motion_model");
    auto& p = c.motion_model;
    p.enabled = mm.Bool("enabled", p.enabled);
    p.bandwidth_hz = mm.Number("bandwidth_hz", p.bandwidth_hz, io::Range::Positive());
    p.damping = mm.Number("damping", p.damping, io::Range::Positive());
    p.delay_s = mm.Number("delay_s", p.delay_s, io::Range::Closed(0.0, 1.0));
    mm.Finish();
  }
  if (m.Has("envelope")) {
    // m for x, y, z; degrees in the file, rad inside for the angles.
    auto e = m.Map("envelope");
    static const char* kKeys[6] = {"x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg"};
    for (int i = 0; i < 6; ++i) {
      const auto v = e.Numbers(kKeys[i], 2);
      if (!(v[0] < 0.0 && v[1] > 0.0)) e.Fail(kKeys[i], "must be [min < 0, max > 0] about neutral");
      const double k = i >= 3 ? kDegToRad : 1.0;
      c.limits.lo[i] = v[0] * k;
      c.limits.hi[i] = v[1] * k;
    }
    e.Finish();
    c.limits.has_envelope = true;
  }
  if (m.Has("velocity_max")) {
    auto e = m.Map("velocity_max");
    static const char* kKeys[6] = {"x", "y", "z", "roll_deg_s", "pitch_deg_s", "yaw_deg_s"};
    for (int i = 0; i < 6; ++i)
      c.limits.vmax[i] = e.Number(kKeys[i], {}, io::Range::Positive()) * (i >= 3 ? kDegToRad : 1.0);
    e.Finish();
    c.limits.has_velocity = true;
  }
  std::string key;
  const std::string problem = GeometryProblem(g, &key);
  if (!problem.empty()) {
    if (key == "leg_length.min") {
      auto legs = m.Map("leg_length");
      legs.Fail("min", problem);
    }
    m.Fail(key, problem);
  }
  m.Finish();
  ValidatePlatformConfig(c);
  return c;
}

PlatformConfig LoadPlatformConfig(const std::string& file) {
  auto m = io::YamlMap::LoadFile(file);
  return PlatformConfigFromYaml(m);
}

std::string DefaultPlatformFile() { return config::DefaultConfigDir() + "/platform/simona.yaml"; }

}  // namespace cybercue::config
