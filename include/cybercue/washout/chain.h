#pragma once
// A configurable 6-DOF washout: channels of blocks (blocks.h). Each channel
// reads one aircraft signal, runs it through its blocks in order and adds the
// result to one pose DOF; several channels may feed the same DOF (e.g. roll
// from the roll-rate channel plus roll tilt coordination).
//
// YAML (config/washout/*.yaml, loaded by config/chain_file.h; unknown keys
// are errors):
//   channels:
//     - name: roll                # free text, used in messages
//       input: p                  # fx fy fz (m/s^2) p q r (rad/s)
//                                 # p_dot q_dot r_dot (rad/s^2) phi theta psi (rad)
//       output: roll              # x y z (m) roll pitch yaw (rad)
//       blocks:
//         - {type: gain, k: 0.6}
//         - {type: high_pass, order: 1, omega: 1.0}   # also zeta, omega_b, k
//         - {type: integrator}
//     blocks types: gain {k}; high_pass {order 1..3, omega, zeta, omega_b, k};
//     low_pass {order 1..2, omega, zeta, k}; integrator {}; rate_limit {rate};
//     magnitude_limit {limit}.
// Consecutive linear blocks (gain, high_pass, low_pass, integrator) are fused
// when the chain is built: their transfer functions are multiplied, common
// factors of s cancelled exactly, and the product discretised once
// (first-order hold). The cascade is then exact for an input linear between
// samples. Discretising each block on its own is not: a trapezoid integrator
// after a high-pass misses O(dt^2) of the high-pass transient, which the next
// integrator turns into a position drift (2.5 mm per minute in the classical
// sway channel). A run of one block is built as that block itself, so the
// Eq. (1) chain is exactly the spine's LtiFilter. Rate and magnitude limits
// are nonlinear and end a run.
// The chain's units follow from its blocks: a channel must end in the unit of
// its output (m or rad); the loader cannot check that, the shipped files say
// it in comments.
//
// The complete classical chain (Reid & Nahon 1985) needs stages that mix
// DOFs. They run before the channels, every tick, and give the channels
// derived inputs (the raw inputs above are unchanged by them):
//   pilot_reference_point:          # optional
//     aircraft: [x, y, z]           # m, body axes, the point from the aircraft
//                                   # c.g.: f_ref = f + w_dot x r + w x (w x r);
//                                   # default 0 (inputs already at the point)
//     cabin: [x, y, z]              # m, platform frame, the same point from the
//                                   # platform origin (simulator side, cueing/)
//   scale: {fx: k, ..., r: k}       # -, per input (default 1): f_s = k f_ref
//   limit: {fx: L, ..., r: L}       # SI, |f_s|, |w_s| <= L (default none)
// Derived inputs:
//   fx_s fy_s fz_s  scaled, limited specific force (minus level 1 g), m/s^2
//   p_s q_s r_s     scaled, limited body rates, rad/s
//   phi_dot theta_dot psi_dot   Euler rates T_s(beta_S) w_s, rad/s, with the
//                   chain's attitude beta_S of the previous tick:
//     phi_dot = p + (q sin phi + r cos phi) tan theta
//     theta_dot = q cos phi - r sin phi
//     psi_dot = (q sin phi + r cos phi) / cos theta
//   ax ay az        inertial acceleration a = L_IS(beta_S) (f_s - g e_z) + g e_z
//                   (m/s^2, z down, a = f_s at level), with L_IS = Rz Ry Rx and
//                   this tick's attitude beta_S. To use it the channels with
//                   rotational outputs run first (in file order), then the
//                   translational ones; a rotational channel may not read
//                   ax/ay/az (load error: that would be an algebraic loop).
// Linearised about level, a = f_s + (-g theta_S, g phi_S, 0): the tilt's
// gravity component is removed from the translational channel.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cybercue/washout/aircraft_motion.h"
#include "cybercue/washout/blocks.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::washout {

enum class Input {
  kFx,
  kFy,
  kFz,
  kP,
  kQ,
  kR,
  kPDot,
  kQDot,
  kRDot,
  kPhi,
  kTheta,
  kPsi,
  // derived (see the header comment)
  kFxS,
  kFyS,
  kFzS,
  kPS,
  kQS,
  kRS,
  kPhiDot,
  kThetaDot,
  kPsiDot,
  kAx,
  kAy,
  kAz
};
inline constexpr int kInputCount = 24;
inline bool IsRotational(PoseIndex o) { return o >= kRoll; }

struct BlockSpec {
  enum class Type { kGain, kHighPass, kLowPass, kIntegrator, kRateLimit, kMagnitudeLimit };
  Type type = Type::kGain;
  double k = 1.0;        // gain, high_pass, low_pass
  int order = 1;         // high_pass, low_pass
  double omega = 1.0;    // rad/s
  double zeta = 1.0;     // -
  double omega_b = 0.0;  // rad/s, high_pass order 3
  double rate = 1.0;     // rate_limit, [u]/s
  double limit = 1.0;    // magnitude_limit, [u]
  // Throws std::invalid_argument for bad parameters.
  Block Build(double dt, Hold hold = Hold::kLinear) const;
  bool IsLinear() const { return type != Type::kRateLimit && type != Type::kMagnitudeLimit; }
  // The transfer function of a linear block; throws std::invalid_argument.
  signal::TransferFunction Tf() const;
};

struct ChannelSpec {
  std::string name;
  Input input = Input::kPhi;
  PoseIndex output = kRoll;
  std::vector<BlockSpec> blocks;
};

// A stage that computes the whole pose in place of the channels: a planner
// such as the MPC block (cybercue/mpc/), which another area builds and the
// chain file names with a top-level `type:` (config/chain_file.h). The chain
// calls Step() once per tick and returns its pose unchanged.
class PoseStage {
 public:
  virtual ~PoseStage() = default;
  virtual void Reset() noexcept = 0;
  // Runs in the tick: no allocation, no locks (every implementation).
  virtual Pose Step(const AircraftMotion& in) noexcept = 0;
  // True when the last Step() was not the stage's unconstrained linear
  // response (a constraint bound or a fallback), as nonlinear_active().
  virtual bool Active() const noexcept = 0;
  // True when the stage can no longer plan and whoever moves a platform must
  // take its safe path: a planner whose fallback has persisted (latched until
  // Reset()). A stage that cannot fail keeps the default.
  // Runs in the tick: no allocation, no locks.
  virtual bool Fault() const noexcept { return false; }
  // Ticks since Reset() on which the stage used a fallback in place of its
  // plan (an MPC solve that did not converge). Runs in the tick.
  virtual std::uint64_t Fallbacks() const noexcept { return 0; }
};
// Builds a stage for a sample period and input hold (at chain construction,
// off the tick; may allocate and throw InputError).
class PoseStageFactory {
 public:
  virtual ~PoseStageFactory() = default;
  virtual std::unique_ptr<PoseStage> Build(double dt, Hold hold) const = 0;
};

// Scaling and limiting of (fx, fy, fz, p, q, r), in that order.
struct InputShaping {
  std::array<double, 6> scale{1, 1, 1, 1, 1, 1};                                            // -
  std::array<double, 6> limit{kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit};  // SI
  static constexpr double kNoLimit = std::numeric_limits<double>::infinity();
};

struct ChainSpec {
  std::string source;  // file name or a description, for messages
  std::vector<ChannelSpec> channels;
  InputShaping shaping;
  Eigen::Vector3d aircraft_point = Eigen::Vector3d::Zero();  // m, body axes from the c.g.
  Eigen::Vector3d cabin_point = Eigen::Vector3d::Zero();     // m, platform frame
  // How the aircraft inputs vary between samples; every linear block and
  // fused run is discretised exactly for it (lti_filter.h). Not a key of the
  // chain file: the caller states it (`cybercue cue --hold`); the default is
  // what the task and the host use.
  Hold hold = Hold::kLinear;
  // When set, the chain is this stage (channels, shaping and reference point
  // unused): the chain file's `type: mpc`.
  std::shared_ptr<const PoseStageFactory> stage;
};

// The seed's Eq. (1) as a one-block chain phi -> roll:
//   no motion (K = 0 or omega = inf):  gain 0
//   omega = 0:                         gain K
//   otherwise:                         high_pass order 1, k = K, omega
// It reproduces LtiFilter(RollWashoutTf(c), dt) bit for bit.
ChainSpec Eq1ChainSpec(const Condition& c);

// The chain, built for a sample period. Non-copyable; Reset() before use is
// not needed (a new chain is at rest).
class WashoutChain {
 public:
  // Throws InputError naming the source and channel for bad parameters.
  WashoutChain(const ChainSpec& spec, double dt);
  WashoutChain(const WashoutChain&) = delete;
  WashoutChain& operator=(const WashoutChain&) = delete;
  WashoutChain(WashoutChain&&) = default;
  WashoutChain& operator=(WashoutChain&&) = default;

  void Reset() noexcept;
  // The pose cue for this tick: the sum of the channels feeding each DOF (a
  // DOF fed by no channel is 0; one fed by one channel is exactly that
  // channel's output). Runs in the tick: no allocation, no locks.
  Pose Step(const AircraftMotion& in) noexcept;

  double dt() const { return dt_; }
  const ChainSpec& spec() const { return spec_; }
  // True when, in the last Step(), a nonlinear element changed its input: an
  // input limit, a rate limit or a magnitude limit (so the chain was not
  // behaving as its linear transfer functions).
  bool nonlinear_active() const { return nonlinear_active_; }
  // Number of filters each channel runs after fusion (for tests and docs).
  std::vector<size_t> StagesPerChannel() const;
  // The planner stage of a `type:` chain, else null.
  PoseStage* stage() const { return stage_.get(); }
  // The planner stage's Fault() (false for a chain of channels).
  // Runs in the tick: no allocation, no locks.
  bool stage_fault() const noexcept { return stage_ && stage_->Fault(); }
  // The planner stage's Fallbacks() (0 for a chain of channels).
  std::uint64_t stage_fallbacks() const noexcept { return stage_ ? stage_->Fallbacks() : 0; }

 private:
  struct Channel {
    Input input;
    PoseIndex output;
    std::vector<Block> blocks;
  };
  void Derive(const AircraftMotion& in) noexcept;
  void RunChannels(bool rotational, Pose* pose, bool* fed) noexcept;

  ChainSpec spec_;
  double dt_;
  std::vector<Channel> channels_;
  std::unique_ptr<PoseStage> stage_;
  bool shaping_ = false;                 // any scale != 1 or finite limit
  bool needs_derived_ = false;           // some channel reads a derived input
  bool needs_accel_ = false;             // some channel reads ax/ay/az
  bool transfer_ = false;                // aircraft_point != 0
  std::array<double, kInputCount> v_{};  // this tick's inputs
  // sin and cos of the chain's roll and pitch of the last tick (Euler-rate
  // transform; computed once per tick with the specific-force rotation).
  double sphi_ = 0.0, cphi_ = 1.0, sth_ = 0.0, cth_ = 1.0;
  bool nonlinear_active_ = false;
};

const char* InputName(Input in);
// Parses an input name ("fx", "phi_dot", ...); false if unknown.
bool ParseInput(const std::string& name, Input* out);
// The transfer function of a channel's blocks with every limit idle
// (rate and magnitude limits as 1): its linearised response.
signal::TransferFunction ChannelTf(const ChannelSpec& ch);
const char* OutputName(PoseIndex out);

}  // namespace cybercue::washout
