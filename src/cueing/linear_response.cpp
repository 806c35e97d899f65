#include "cybercue/cueing/linear_response.h"

#include <cmath>
#include <string>

#include "cybercue/error.h"

namespace cybercue::cueing {
namespace {
constexpr const char* kChannels[] = {"fx", "fy", "fz", "p", "q", "r"};
constexpr const char* kOutputs[] = {"f_x_sim", "f_y_sim", "f_z_sim", "p_sim", "q_sim", "r_sim"};
using washout::Input;
using washout::kGravity;
}  // namespace

const char* ChannelName(Channel c) { return kChannels[static_cast<int>(c)]; }
const char* SimOutputName(int i) { return (i >= 0 && i < 6) ? kOutputs[i] : "?"; }

bool ParseChannel(const std::string& s, Channel* out) {
  for (int i = 0; i < 6; ++i)
    if (s == kChannels[i]) {
      *out = static_cast<Channel>(i);
      return true;
    }
  return false;
}

bool ParseSimOutput(const std::string& s, int* out) {
  for (int i = 0; i < 6; ++i)
    if (s == kOutputs[i]) {
      *out = i;
      return true;
    }
  return false;
}

Complex ActuatorResponse(const platform::MotionModelParams* m, double omega) {
  if (m == nullptr) return 1.0;
  const double wn = 2.0 * M_PI * m->bandwidth_hz;
  const Complex s(0.0, omega);
  return wn * wn * std::exp(-s * m->delay_s) / (s * s + 2.0 * m->damping * wn * s + wn * wn);
}

bool HasLinearResponse(const washout::ChainSpec& chain) { return chain.stage == nullptr; }

Response6 LinearPoseResponse(const washout::ChainSpec& chain, Channel input, double omega) {
  if (!HasLinearResponse(chain))
    throw InputError(chain.source + ": a planner chain (type: mpc) has no linear frequency response");
  const Complex s(0.0, omega);
  // Aircraft motion amplitudes: f (3), w (3), w_dot (3), attitude (3).
  Complex f[3] = {}, w[3] = {}, wd[3] = {}, att[3] = {};
  const int c = static_cast<int>(input);
  if (c < 3) {
    f[c] = 1.0;
  } else {
    w[c - 3] = 1.0;
    wd[c - 3] = s;
    att[c - 3] = 1.0 / s;
  }
  // f_ref = f + w_dot x r (linear part of the rigid-body transfer).
  const auto& r = chain.aircraft_point;
  Complex fr[3] = {f[0] + wd[1] * r[2] - wd[2] * r[1], f[1] + wd[2] * r[0] - wd[0] * r[2],
                   f[2] + wd[0] * r[1] - wd[1] * r[0]};
  std::array<Complex, washout::kInputCount> v{};
  auto at = [&v](Input in) -> Complex& { return v[static_cast<size_t>(in)]; };
  at(Input::kFx) = fr[0];
  at(Input::kFy) = fr[1];
  at(Input::kFz) = fr[2];
  at(Input::kP) = w[0];
  at(Input::kQ) = w[1];
  at(Input::kR) = w[2];
  at(Input::kPDot) = wd[0];
  at(Input::kQDot) = wd[1];
  at(Input::kRDot) = wd[2];
  at(Input::kPhi) = att[0];
  at(Input::kTheta) = att[1];
  at(Input::kPsi) = att[2];
  const auto& k = chain.shaping.scale;
  at(Input::kFxS) = k[0] * fr[0];
  at(Input::kFyS) = k[1] * fr[1];
  at(Input::kFzS) = k[2] * fr[2];
  at(Input::kPS) = k[3] * w[0];
  at(Input::kQS) = k[4] * w[1];
  at(Input::kRS) = k[5] * w[2];
  at(Input::kPhiDot) = at(Input::kPS);
  at(Input::kThetaDot) = at(Input::kQS);
  at(Input::kPsiDot) = at(Input::kRS);
  Response6 pose{};
  for (bool rotational : {true, false}) {
    if (!rotational) {
      at(Input::kAx) = at(Input::kFxS) - kGravity * pose[4];
      at(Input::kAy) = at(Input::kFyS) + kGravity * pose[3];
      at(Input::kAz) = at(Input::kFzS);
    }
    for (const auto& ch : chain.channels) {
      if (washout::IsRotational(ch.output) != rotational) continue;
      pose[static_cast<size_t>(ch.output)] +=
          signal::FrequencyResponse(washout::ChannelTf(ch), omega) * v[static_cast<size_t>(ch.input)];
    }
  }
  return pose;
}

Response6 LinearCueResponse(const washout::ChainSpec& chain, const platform::MotionModelParams* model, Channel input,
                            double omega) {
  Response6 q = LinearPoseResponse(chain, input, omega);
  const Complex A = ActuatorResponse(model, omega);
  for (auto& x : q) x *= A;
  const Complex s(0.0, omega);
  const auto& r = chain.cabin_point;
  // beta x r
  const Complex bxr[3] = {q[4] * r[2] - q[5] * r[1], q[5] * r[0] - q[3] * r[2], q[3] * r[1] - q[4] * r[0]};
  Response6 out{};
  out[0] = s * s * (q[0] + bxr[0]) + kGravity * q[4];
  out[1] = s * s * (q[1] + bxr[1]) - kGravity * q[3];
  out[2] = s * s * (q[2] + bxr[2]);
  out[3] = s * q[3];
  out[4] = s * q[4];
  out[5] = s * q[5];
  return out;
}

}  // namespace cybercue::cueing
