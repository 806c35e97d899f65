#include "cybercue/washout/chain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "cybercue/error.h"

namespace cybercue::washout {
namespace {

struct NamedInput {
  const char* name;
  Input input;
};
constexpr NamedInput kInputs[] = {{"fx", Input::kFx},
                                  {"fy", Input::kFy},
                                  {"fz", Input::kFz},
                                  {"p", Input::kP},
                                  {"q", Input::kQ},
                                  {"r", Input::kR},
                                  {"p_dot", Input::kPDot},
                                  {"q_dot", Input::kQDot},
                                  {"r_dot", Input::kRDot},
                                  {"phi", Input::kPhi},
                                  {"theta", Input::kTheta},
                                  {"psi", Input::kPsi},
                                  {"fx_s", Input::kFxS},
                                  {"fy_s", Input::kFyS},
                                  {"fz_s", Input::kFzS},
                                  {"p_s", Input::kPS},
                                  {"q_s", Input::kQS},
                                  {"r_s", Input::kRS},
                                  {"phi_dot", Input::kPhiDot},
                                  {"theta_dot", Input::kThetaDot},
                                  {"psi_dot", Input::kPsiDot},
                                  {"ax", Input::kAx},
                                  {"ay", Input::kAy},
                                  {"az", Input::kAz}};
constexpr const char* kShaped[] = {"fx", "fy", "fz", "p", "q", "r"};
constexpr int kFirstDerived = static_cast<int>(Input::kFxS);
bool IsDerived(Input in) { return static_cast<int>(in) >= kFirstDerived; }
bool IsAccel(Input in) { return in == Input::kAx || in == Input::kAy || in == Input::kAz; }
constexpr const char* kOutputs[] = {"x", "y", "z", "roll", "pitch", "yaw"};

// R = Rz(yaw) Ry(pitch) Rx(roll), body to inertial (as platform::EulerToRotation),
// from the sines and cosines of the angles.
Eigen::Matrix3d Rotation(double sr, double cr, double sp, double cp, double yaw) noexcept {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
      -sp, cp * sr, cp * cr;
  return R;
}

}  // namespace

const char* InputName(Input in) {
  for (const auto& n : kInputs)
    if (n.input == in) return n.name;
  return "?";
}
const char* OutputName(PoseIndex out) { return kOutputs[static_cast<int>(out)]; }

bool ParseInput(const std::string& name, Input* out) {
  for (const auto& n : kInputs)
    if (name == n.name) {
      *out = n.input;
      return true;
    }
  return false;
}

signal::TransferFunction ChannelTf(const ChannelSpec& ch) {
  std::vector<BlockSpec> linear;
  for (const auto& b : ch.blocks)
    if (b.IsLinear()) linear.push_back(b);
  signal::TransferFunction tf{{1.0}, {1.0}};
  for (const auto& b : linear) tf = signal::Series(tf, b.Tf());
  while (tf.num.size() > 1 && tf.den.size() > 1 && tf.num.back() == 0.0 && tf.den.back() == 0.0) {
    tf.num.pop_back();
    tf.den.pop_back();
  }
  return tf;
}

Block BlockSpec::Build(double dt, Hold hold) const {
  switch (type) {
    case Type::kGain:
      return Gain(k);
    case Type::kHighPass:
      return HighPass({order, omega, zeta, omega_b, k}, dt, hold);
    case Type::kLowPass:
      return LowPass({order, omega, zeta, k}, dt, hold);
    case Type::kIntegrator:
      return Integrator(dt, hold);
    case Type::kRateLimit:
      return RateLimit(rate, dt);
    case Type::kMagnitudeLimit:
      return MagnitudeLimit(limit);
  }
  throw std::invalid_argument("unknown block type");
}

signal::TransferFunction BlockSpec::Tf() const {
  switch (type) {
    case Type::kGain:
      if (!std::isfinite(k)) throw std::invalid_argument("k must be finite");
      return {{k}, {1.0}};
    case Type::kHighPass:
      return HighPass::Tf({order, omega, zeta, omega_b, k});
    case Type::kLowPass:
      return LowPass::Tf({order, omega, zeta, k});
    case Type::kIntegrator:
      return {{1.0}, {1.0, 0.0}};
    default:
      throw std::invalid_argument("not a linear block");
  }
}

namespace {

// Product of transfer functions with common factors of s cancelled exactly
// (trailing zero coefficients of numerator and denominator).
signal::TransferFunction Fuse(const std::vector<BlockSpec>& run) {
  signal::TransferFunction tf{{1.0}, {1.0}};
  for (const auto& b : run) tf = signal::Series(tf, b.Tf());
  while (tf.num.size() > 1 && tf.den.size() > 1 && tf.num.back() == 0.0 && tf.den.back() == 0.0) {
    tf.num.pop_back();
    tf.den.pop_back();
  }
  return tf;
}

}  // namespace

ChainSpec Eq1ChainSpec(const Condition& c) {
  BlockSpec b;
  if (IsNoMotion(c)) {
    b.type = BlockSpec::Type::kGain;
    b.k = 0.0;
  } else if (c.omega == 0.0) {
    b.type = BlockSpec::Type::kGain;
    b.k = c.K;
  } else {
    b.type = BlockSpec::Type::kHighPass;
    b.order = 1;
    b.k = c.K;
    b.omega = c.omega;
  }
  ChainSpec s;
  s.source = "Eq. (1) chain for condition '" + c.name + "'";
  s.channels.push_back({"roll-eq1", Input::kPhi, kRoll, {b}});
  return s;
}

WashoutChain::WashoutChain(const ChainSpec& spec, double dt) : spec_(spec), dt_(dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) throw InputError(spec.source + ": dt must be > 0");
  if (spec.stage) {
    stage_ = spec.stage->Build(dt, spec.hold);
    return;
  }
  for (const auto& ch : spec.channels) {
    Channel c{ch.input, ch.output, {}};
    size_t i = 0;
    try {
      while (i < ch.blocks.size()) {
        size_t j = i;
        while (j < ch.blocks.size() && ch.blocks[j].IsLinear()) ++j;
        if (j - i >= 2) {
          for (size_t b = i; b < j; ++b) (void)ch.blocks[b].Build(dt);  // validates
          c.blocks.push_back(
              LinearFilter(Fuse({ch.blocks.begin() + static_cast<long>(i), ch.blocks.begin() + static_cast<long>(j)}),
                           dt, spec.hold));
          i = j;
        } else {
          c.blocks.push_back(ch.blocks[i].Build(dt, spec.hold));
          ++i;
        }
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(spec.source + ": channel '" + ch.name + "' block " + std::to_string(i + 1) + ": " + e.what());
    }
    if (IsDerived(ch.input)) needs_derived_ = true;
    if (IsAccel(ch.input)) needs_accel_ = true;
    channels_.push_back(std::move(c));
  }
  for (size_t i = 0; i < 6; ++i) {
    const double k = spec.shaping.scale[i], l = spec.shaping.limit[i];
    if (!std::isfinite(k)) throw InputError(spec.source + ": scale." + kShaped[i] + " must be finite");
    if (!(l > 0.0)) throw InputError(spec.source + ": limit." + kShaped[i] + " must be > 0");
    if (k != 1.0 || std::isfinite(l)) shaping_ = true;
  }
  if (!spec.aircraft_point.allFinite() || !spec.cabin_point.allFinite())
    throw InputError(spec.source + ": pilot_reference_point must be finite");
  transfer_ = spec.aircraft_point.squaredNorm() > 0.0;
}

std::vector<size_t> WashoutChain::StagesPerChannel() const {
  std::vector<size_t> n;
  for (const auto& c : channels_) n.push_back(c.blocks.size());
  return n;
}

void WashoutChain::Reset() noexcept {
  if (stage_) stage_->Reset();
  for (auto& c : channels_)
    for (auto& b : c.blocks) ResetBlock(b);
  sphi_ = sth_ = 0.0;
  cphi_ = cth_ = 1.0;
  nonlinear_active_ = false;
}

void WashoutChain::Derive(const AircraftMotion& m) noexcept {
  auto at = [this](Input in) -> double& { return v_[static_cast<size_t>(in)]; };
  Eigen::Vector3d f(m.fx, m.fy, m.fz);
  const Eigen::Vector3d w(m.p, m.q, m.r);
  if (transfer_) {
    // Rigid-body transfer from the c.g. to the reference point.
    const Eigen::Vector3d w_dot(m.p_dot, m.q_dot, m.r_dot);
    const Eigen::Vector3d& r = spec_.aircraft_point;
    f += w_dot.cross(r) + w.cross(w.cross(r));
  }
  at(Input::kFx) = f[0];
  at(Input::kFy) = f[1];
  at(Input::kFz) = f[2];
  at(Input::kP) = m.p;
  at(Input::kQ) = m.q;
  at(Input::kR) = m.r;
  at(Input::kPDot) = m.p_dot;
  at(Input::kQDot) = m.q_dot;
  at(Input::kRDot) = m.r_dot;
  at(Input::kPhi) = m.phi;
  at(Input::kTheta) = m.theta;
  at(Input::kPsi) = m.psi;
  if (!needs_derived_) return;
  const double raw[6] = {f[0], f[1], f[2], m.p, m.q, m.r};
  double sh[6];
  for (size_t i = 0; i < 6; ++i) {
    const double u = spec_.shaping.scale[i] * raw[i];
    const double l = spec_.shaping.limit[i];
    if (u > l || u < -l) nonlinear_active_ = true;
    sh[i] = std::clamp(u, -l, l);
  }
  for (int i = 0; i < 6; ++i) v_[static_cast<size_t>(kFirstDerived + i)] = sh[i];
  // Euler-rate transform with last tick's attitude.
  const double qr = sh[4] * sphi_ + sh[5] * cphi_;
  at(Input::kPhiDot) = sh[3] + qr * sth_ / cth_;
  at(Input::kThetaDot) = sh[4] * cphi_ - sh[5] * sphi_;
  at(Input::kPsiDot) = qr / cth_;
}

void WashoutChain::RunChannels(bool rotational, Pose* pose, bool* fed) noexcept {
  for (auto& c : channels_) {
    if (IsRotational(c.output) != rotational) continue;
    double v = v_[static_cast<size_t>(c.input)];
    for (auto& b : c.blocks) {
      v = StepBlock(b, v);
      if (BlockActive(b)) nonlinear_active_ = true;
    }
    // The first channel assigns (so a one-channel DOF is bit-identical to its
    // channel, including the sign of zero); later ones add.
    if (fed[c.output]) {
      (*pose)[c.output] += v;
    } else {
      (*pose)[c.output] = v;
      fed[c.output] = true;
    }
  }
}

Pose WashoutChain::Step(const AircraftMotion& in) noexcept {
  if (stage_) {
    const Pose pose = stage_->Step(in);
    nonlinear_active_ = stage_->Active();
    return pose;
  }
  Pose pose = Pose::Zero();
  bool fed[6] = {false, false, false, false, false, false};
  nonlinear_active_ = false;
  Derive(in);
  // Rotational channels first: the specific-force rotation needs this tick's
  // attitude. Channels of one DOF keep their file order.
  RunChannels(true, &pose, fed);
  if (needs_accel_) {
    sphi_ = std::sin(pose[kRoll]);
    cphi_ = std::cos(pose[kRoll]);
    sth_ = std::sin(pose[kPitch]);
    cth_ = std::cos(pose[kPitch]);
    const Eigen::Matrix3d R = Rotation(sphi_, cphi_, sth_, cth_, pose[kYaw]);
    const Eigen::Vector3d fs(v_[static_cast<size_t>(Input::kFxS)], v_[static_cast<size_t>(Input::kFyS)],
                             v_[static_cast<size_t>(Input::kFzS)] - kGravity);
    Eigen::Vector3d a = R * fs;
    a[2] += kGravity;
    v_[static_cast<size_t>(Input::kAx)] = a[0];
    v_[static_cast<size_t>(Input::kAy)] = a[1];
    v_[static_cast<size_t>(Input::kAz)] = a[2];
  }
  RunChannels(false, &pose, fed);
  if (needs_derived_ && !needs_accel_) {  // else cached above
    sphi_ = std::sin(pose[kRoll]);
    cphi_ = std::cos(pose[kRoll]);
    sth_ = std::sin(pose[kPitch]);
    cth_ = std::cos(pose[kPitch]);
  }
  return pose;
}

}  // namespace cybercue::washout
