#pragma once
// A stick profile: which joystick and axis fly the roll-tracking task, and how
// its raw SDL axis value becomes the stick u of the run files (roll-equivalent
// degrees). Loaded from a strict YAML file (unknown keys are errors, every
// error one line "<file>:<line>: key '<key>': <problem>"), written by the
// calibration (`cybercue cockpit --calibrate --out stick.yaml`).
//
// Keys (the one list: kProfileKeys below; docs/stick.md repeats it):
//   device    string  default ""     "" = the first joystick SDL lists;
//                                    32 hex digits = that exact SDL GUID;
//                                    anything else = a case-insensitive
//                                    substring of the device name
//   axis      integer default 0      [0, 255]; SDL axis index on that device
//   invert    bool    default false  flips the sign of u
//   gain_deg  number  required       (0, inf): degrees of u per full deflection
//   deadband  number  default 0      [0, 1): fraction of the half-range
//   centre    integer default 0      raw value at rest, (min, max)
//   min       integer default -32768 raw value at full negative deflection
//   max       integer default 32767  raw value at full positive deflection
//   (min, centre, max within SDL's raw range [-32768, 32767], min < centre < max)
//
// The mapping, raw SDL axis value -> u (degrees), applied per sample:
//   d  = (raw - centre) / (max - centre)   for raw >= centre
//      = (raw - centre) / (centre - min)   for raw <  centre
//   d  = clamp(d, -1, 1)                   (a range calibrated too narrow saturates)
//   d' = sign(d) (|d| - deadband) / (1 - deadband)   for |d| > deadband, else 0
//        -- rescaled, so d' is continuous at the deadband's edge and full
//        deflection still reaches +-1
//   d' = -d'                               when invert
//   u  = gain * d'
// so raw = max gives +gain_deg and raw = min gives -gain_deg (the signs swap
// with invert), and raw = centre gives exactly 0.
#include <array>
#include <string>

namespace cybercue::stick {

inline constexpr int kRawMin = -32768;  // SDL_JOYSTICK_AXIS_MIN
inline constexpr int kRawMax = 32767;   // SDL_JOYSTICK_AXIS_MAX
inline constexpr int kMaxAxis = 255;

struct StickProfile {
  std::string device;  // see above; "" = first joystick
  int axis = 0;        // SDL axis index
  bool invert = false;
  double gain_deg = 0.0;  // deg of u per full deflection; > 0 (required in files)
  double deadband = 0.0;  // fraction of the half-range, [0, 1)
  int centre = 0;         // raw SDL units
  int min = kRawMin;
  int max = kRawMax;
  std::string file;  // where it was loaded from (for messages; not written)
};

// One row per profile key, in file order: what LoadStickProfile accepts and
// WriteStickProfile writes (a test checks docs/stick.md names each one).
struct ProfileKey {
  const char* key;
  const char* type;
  const char* default_text;  // "required" when there is no default
  const char* range;
  const char* meaning;
};
inline constexpr std::array<ProfileKey, 8> kProfileKeys{{
    {"device", "string", "\"\"", "-",
     "\"\": first joystick; 32 hex digits: exact SDL GUID; else a case-insensitive name substring"},
    {"axis", "integer", "0", "[0, 255]", "SDL axis index on the device"},
    {"invert", "bool", "false", "-", "flips the sign of u"},
    {"gain", "number", "required", "(0, inf)", "degrees of u per full deflection"},
    {"deadband", "number", "0", "[0, 1)", "fraction of the half-range; rescaled outside it"},
    {"centre", "integer", "0", "(min, max)", "raw SDL value at rest"},
    {"min", "integer", "-32768", "[-32768, centre)", "raw SDL value at full negative deflection"},
    {"max", "integer", "32767", "(centre, 32767]", "raw SDL value at full positive deflection"},
}};

// Reads and validates a profile; throws InputError (one line naming file,
// line and key) on a missing file, unknown key, bad type or value.
StickProfile LoadStickProfile(const std::string& path);
// Validates a profile built in code (the calibration's result): throws
// InputError "<label>: key '<key>': <problem>".
void ValidateStickProfile(const StickProfile& p, const std::string& label);
// The profile as YAML text that LoadStickProfile reads back to the same values.
std::string StickProfileYaml(const StickProfile& p);
// Validates, then writes atomically (io::WriteTextFile: the whole file or none).
void WriteStickProfile(const std::string& path, const StickProfile& p);

// The normalised deflection d' in [-1, 1] after clamp, deadband and invert.
// Runs in the tick (the reader's, per stick sample): no allocation, no locks.
double Deflection(const StickProfile& p, int raw) noexcept;
// u in degrees: gain_deg * Deflection(p, raw).
// Runs in the tick (the reader's, per stick sample): no allocation, no locks.
double MapAxis(const StickProfile& p, int raw) noexcept;

}  // namespace cybercue::stick
