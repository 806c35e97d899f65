#pragma once
// The analytic frequency response of the complete cueing chain, linearised
// about level and at rest (small amplitudes, every limit idle):
//   aircraft input -> washout chain (washout/chain.h, its channels' transfer
//   functions and the frame stages linearised) -> [actuator model] ->
//   simulator cue at the cabin reference point (simulator_cue.h).
// With beta = (phi, theta, psi) the chain's attitude and s = j omega:
//   f_ref = f + (s w) x r_aircraft               (w x (w x r) is second order)
//   f_s = S_f f_ref,  w_s = S_w w,  Euler rates = w_s
//   a = f_s + (-g theta, g phi, 0)               (rotation of f_s - g e_z)
//   pose DOF = sum over its channels of H_channel(s) * channel input
//   actuator: each leg l = A(s) l_cmd, A(s) = w_n^2 e^{-s tau} / (s^2 + 2 zeta w_n s + w_n^2);
//             the legs are linear in the pose to first order (l = J q), so the
//             pose of the modelled legs is A(s) q
//   f_sim = s^2 (x + beta x r_cabin) + (g theta, -g phi, 0),  w_sim = s beta.
// Aircraft inputs are moved kinematically consistently: a unit sine of p also
// moves phi = p / s and p_dot = s p (and likewise q, r); a sine of fx moves
// fx alone.
#include <array>
#include <complex>

#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/chain.h"

namespace cybercue::cueing {

using Complex = std::complex<double>;
using Response6 = std::array<Complex, 6>;

// The aircraft channels an OMCT test drives and the simulator outputs it
// measures (order fx, fy, fz, p, q, r for both).
enum class Channel { kFx = 0, kFy, kFz, kP, kQ, kR };
const char* ChannelName(Channel c);  // "fx" .. "r"
const char* SimOutputName(int i);    // "f_x_sim" .. "r_sim"
bool ParseChannel(const std::string& s, Channel* out);
bool ParseSimOutput(const std::string& s, int* out);

// Actuator response A(j omega) (1 when `model` is null).
Complex ActuatorResponse(const platform::MotionModelParams* model, double omega);

// True when the chain is channels of linear filters with a frequency
// response; false for a planner (`type: mpc`, ChainSpec::stage), whose
// response is a describing function that depends on the amplitude.
bool HasLinearResponse(const washout::ChainSpec& chain);

// Complex pose amplitudes (x, y, z m; roll, pitch, yaw rad) per unit input.
// Both functions throw InputError for a chain without a linear response.
Response6 LinearPoseResponse(const washout::ChainSpec& chain, Channel input, double omega);
// Complex simulator-cue amplitudes (f_x_sim..r_sim) per unit input, with the
// actuator model when `model` is not null.
Response6 LinearCueResponse(const washout::ChainSpec& chain, const platform::MotionModelParams* model, Channel input,
                            double omega);

}  // namespace cybercue::cueing
