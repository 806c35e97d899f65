#include "cybercue/io/number.h"
#include "cybercue/stick/stick_profile.h"

#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/yaml_reader.h"

namespace cybercue::stick {
namespace {

// The cross-field and range checks shared by the loader (which has a YamlMap
// and so file:line) and ValidateStickProfile (a profile built in code).
template <typename FailFn>
void CheckValues(const StickProfile& p, FailFn fail) {
  if (p.axis < 0 || p.axis > kMaxAxis)
    fail("axis", "value " + std::to_string(p.axis) + " is outside [0, " + std::to_string(kMaxAxis) + "]");
  if (!(std::isfinite(p.gain_deg) && p.gain_deg > 0.0))
    fail("gain",
         "value " + io::FormatNumber(p.gain_deg) + " must be finite and > 0 (degrees of u per full deflection)");
  if (!(p.deadband >= 0.0 && p.deadband < 1.0))
    fail("deadband", "value " + io::FormatNumber(p.deadband) + " is outside [0, 1) (a fraction of the half-range)");
  if (p.min < kRawMin || p.min > kRawMax)
    fail("min", "value " + std::to_string(p.min) + " is outside SDL's raw range [-32768, 32767]");
  if (p.max < kRawMin || p.max > kRawMax)
    fail("max", "value " + std::to_string(p.max) + " is outside SDL's raw range [-32768, 32767]");
  if (p.centre < kRawMin || p.centre > kRawMax)
    fail("centre", "value " + std::to_string(p.centre) + " is outside SDL's raw range [-32768, 32767]");
  if (!(p.min < p.centre))
    fail("min", "value " + std::to_string(p.min) + " must be below centre (" + std::to_string(p.centre) + ")");
  if (!(p.centre < p.max))
    fail("max", "value " + std::to_string(p.max) + " must be above centre (" + std::to_string(p.centre) + ")");
}

}  // namespace

StickProfile LoadStickProfile(const std::string& path) {
  io::YamlMap m = io::YamlMap::LoadFile(path);
  StickProfile p;
  p.file = path;
  // Read in kProfileKeys order, with the defaults and ranges listed there.
  p.device = m.String("device", std::string());
  p.axis = static_cast<int>(m.Integer("axis", 0, io::Range::Closed(0, kMaxAxis)));
  p.invert = m.Bool("invert", false);
  p.gain_deg = m.Number("gain", std::nullopt, io::Range::Positive());
  p.deadband = m.Number("deadband", 0.0, io::Range{0.0, 1.0, false, true});
  p.centre = static_cast<int>(m.Integer("centre", 0, io::Range::Closed(kRawMin, kRawMax)));
  p.min = static_cast<int>(m.Integer("min", kRawMin, io::Range::Closed(kRawMin, kRawMax)));
  p.max = static_cast<int>(m.Integer("max", kRawMax, io::Range::Closed(kRawMin, kRawMax)));
  m.Finish();
  CheckValues(p, [&](const std::string& key, const std::string& problem) { m.Fail(key, problem); });
  return p;
}

void ValidateStickProfile(const StickProfile& p, const std::string& label) {
  CheckValues(p, [&](const std::string& key, const std::string& problem) {
    throw InputError(label + ": key '" + key + "': " + problem);
  });
}

std::string StickProfileYaml(const StickProfile& p) {
  YAML::Emitter dev;
  dev << YAML::DoubleQuoted << p.device;
  std::ostringstream os;
  os << "# cybercue stick profile (docs/stick.md). u_deg = gain * d', d' from the\n"
        "# raw SDL axis value through centre/min/max, deadband and invert.\n";
  os << "device: " << dev.c_str() << "\n";
  os << "axis: " << p.axis << "\n";
  os << "invert: " << (p.invert ? "true" : "false") << "\n";
  os << "gain: " << io::FormatNumber(p.gain_deg) << "\n";
  os << "deadband: " << io::FormatNumber(p.deadband) << "\n";
  os << "centre: " << p.centre << "\n";
  os << "min: " << p.min << "\n";
  os << "max: " << p.max << "\n";
  return os.str();
}

void WriteStickProfile(const std::string& path, const StickProfile& p) {
  ValidateStickProfile(p, path);
  io::WriteTextFile(path, StickProfileYaml(p));
}

double Deflection(const StickProfile& p, int raw) noexcept {
  const double off = static_cast<double>(raw) - static_cast<double>(p.centre);
  double d = off >= 0.0 ? off / static_cast<double>(p.max - p.centre) : off / static_cast<double>(p.centre - p.min);
  if (d > 1.0) d = 1.0;
  if (d < -1.0) d = -1.0;
  const double a = std::fabs(d);
  double out = 0.0;
  if (a > p.deadband) out = std::copysign((a - p.deadband) / (1.0 - p.deadband), d);
  return p.invert ? -out : out;
}

double MapAxis(const StickProfile& p, int raw) noexcept { return p.gain_deg * Deflection(p, raw); }

}  // namespace cybercue::stick
