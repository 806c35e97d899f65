#pragma once
// Stick calibration for `cybercue cockpit --calibrate --out stick.yaml`: walks
// the operator through three steps, prompting on `out` and waiting for Enter
// (one line) on `in`:
//   1. hands off: the rest value of every axis is averaged over centre_window
//      after Enter -> centre;
//   2. full RIGHT roll deflection, then Enter; 3. full LEFT, then Enter. While
//      each of these two steps waits, a sampling thread polls the joystick
//      (every sample_period) and keeps every axis's extremes; the position at
//      Enter is read once more, so a value held when Enter comes always counts.
// The axis is options.axis, or (axis < 0) the one with the largest excursion
// over steps 2-3. min/max are that axis's extremes over both steps; where the
// stick is held when Enter comes in step 2 decides invert, so that full right
// gives u = +gain_deg (positive u rolls the aircraft right wing down, as in the
// run files). The positions held at the two Enters must each lie at least
// min_excursion raw units from centre, on opposite sides: otherwise InputError ("calibration: axis 0 moved only ...") and
// nothing is written. End of input (Ctrl-D) is an InputError too.
// Not real-time: allocates, blocks on `in`.
#include <cstdint>
#include <cstdio>
#include <istream>
#include <string>

#include "cybercue/stick/stick_profile.h"

namespace cybercue::stick {

struct CalibrationOptions {
  std::string device;                      // as StickProfile::device; "" = first joystick
  int axis = -1;                           // -1: the axis with the largest excursion
  double gain_deg = 10.0;                  // written to the profile; > 0
  double deadband = 0.0;                   // written to the profile; [0, 1)
  int64_t sample_period_ns = 1'000'000;    // polling while waiting for Enter
  int64_t centre_window_ns = 300'000'000;  // centre averaging after Enter
  int min_excursion = 4096;                // raw units each end must reach from centre (1/8 of the half-range)
};

// Runs the three steps and returns the profile (profile.file = "", device =
// options.device, or the calibrated device's GUID when that is empty): it maps
// the right end to +gain_deg and the left end to -gain_deg.
StickProfile Calibrate(const CalibrationOptions& options, std::istream& in, std::FILE* out);

// Calibrate, then WriteStickProfile(out_path, ...) atomically, and a last line
// on `out` naming the file. What the cockpit's --calibrate calls:
//   stick::CalibrateToFile(opts, out_path, std::cin, stdout);
StickProfile CalibrateToFile(const CalibrationOptions& options, const std::string& out_path, std::istream& in,
                             std::FILE* out);

}  // namespace cybercue::stick
