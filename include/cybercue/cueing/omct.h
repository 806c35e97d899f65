#pragma once
// An OMCT-style frequency-response test of the complete cueing chain
// (ICAO 9625's Objective Motion Cueing Test as far as public sources allow;
// docs/cueing-design.md): for each test and frequency, a sine of one aircraft
// channel drives
//   washout chain -> smooth limiter -> IK -> [actuator model] -> FK ->
//   simulator cue at the cabin reference point (simulator_cue.h),
// the transient is discarded (a whole number of cycles), and over a window of
// a whole number of cycles each output's complex amplitude relative to the
// input's comes from a least-squares fit of cos, sin and a constant at that
// frequency (the single-frequency Fourier coefficient, exact for a window of
// any length). A point is `limited` when anywhere in the run the platform's
// limiter changed a setpoint, a washout limit (input, rate or magnitude
// limit) acted, or the FK of the modelled legs failed: its value is then not
// the chain's linear response, and it is marked, not mixed in.
// A planner chain (`type: mpc`) has no linear response: its points are
// describing functions at the test's amplitude (`analytic` NaN), amplitude-free while no constraint binds (the unconstrained MPC law
// is linear) and `limited` where one did (PoseStage::Active()).
//
// Test file (config/omct/*.yaml; unknown keys are errors):
//   frequencies: [0.1, ...]   # rad/s, each > 0 (required)
//   settle_s: 30              # s, >= 0: discarded transient (rounded up to whole cycles)
//   window_s: 5               # s, > 0: measured window (rounded up to whole cycles, >= 1)
//   tests:
//     - name: roll
//       input: p              # fx fy fz (m/s^2) p q r (rad/s)
//       output: p_sim         # f_x_sim f_y_sim f_z_sim (m/s^2) p_sim q_sim r_sim (rad/s)
//       cross: [f_y_sim]      # optional: cross-coupled outputs measured the same way
//       amplitude: 0.087      # input amplitude, SI, finite and > 0
#include <string>
#include <vector>

#include "cybercue/cueing/linear_response.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/chain.h"

namespace cybercue::cueing {

struct OmctTest {
  std::string name;
  Channel input = Channel::kP;
  int output = 3;          // SimOutputName index
  std::vector<int> cross;  // further outputs
  double amplitude = 0.0;  // SI
};

struct OmctDefinition {
  std::string source;
  std::vector<double> frequencies;  // rad/s
  double settle_s = 30.0;
  double window_s = 5.0;
  std::vector<OmctTest> tests;
};

// Errors: InputError "<file>:<line>: key '<path>': <problem>".
OmctDefinition LoadOmctDefinition(const std::string& file);
std::string DefaultOmctFile();

// Least-squares fit y_i ~ Re(c e^{j omega t_i}) + d over the samples; returns c.
Complex SineFit(const std::vector<double>& t, const std::vector<double>& y, double omega);

struct SineRun {
  Response6 response{};  // output / input complex amplitude, per simulator output
  bool limited = false;  // any of the reasons in the header comment
  int64_t platform_limited_ticks = 0, washout_limited_ticks = 0, fk_faults = 0;
  int64_t ticks = 0;
};

// One sine of `input` with `amplitude` at `omega`. With `actuator`, the
// platform's motion_model parameters are used whether or not its file enables
// the model; without, the platform is driven by the setpoints.
SineRun RunSine(const washout::ChainSpec& chain, const platform::PlatformConfig& platform, bool actuator, Channel input,
                double amplitude, double omega, double settle_s, double window_s, double dt = 0.01);

struct OmctPoint {
  std::string test;
  Channel input = Channel::kP;
  int output = 0;
  bool main = true;  // the test's output (false: a cross-coupled one)
  double omega = 0.0;
  Complex response;
  double gain = 0.0, phase_deg = 0.0;  // |response|, arg(response) in deg (-180, 180]
  bool limited = false;
  double amplitude = 0.0;  // the test's input amplitude (m/s^2 or rad/s)
  // LinearCueResponse, for comparison; NaN when the chain has none
  // (!HasLinearResponse: `response` is then a describing function at
  // `amplitude`).
  Complex analytic;
};

// Every test at every frequency. Runs sharing input and amplitude at one
// frequency are simulated once.
std::vector<OmctPoint> RunOmct(const OmctDefinition& def, const washout::ChainSpec& chain,
                               const platform::PlatformConfig& platform, bool actuator, double dt = 0.01);

}  // namespace cybercue::cueing
