#pragma once
// Model-predictive motion cueing: a washout chain stage (washout::PoseStage)
// that plans the platform's motion over a horizon, inside its limits, to
// minimise the difference between what the pilot would perceive in the
// aircraft and in the simulator. Solved each tick by ProxQP (dense,
// PrimalDualLDLT backend), a header-only QP solver on Eigen.
//
// Model (sample period dt of the chain; the acceleration is held over each
// tick, so the platform part is exact):
//   each DOF (x, y, z, roll, pitch, yaw) and two tilt
//   DOFs (roll_t, pitch_t):  q+ = q + dt v + dt^2/2 a,  v+ = v + dt a
//   pose      = (x, y, z, roll + roll_t, pitch + pitch_t, yaw)
//   simulator specific force at the pilot reference point r (platform frame,
//   `pilot_reference_point.cabin`; minus level 1 g, linearised about level
//   and rest, alpha the rotational accelerations (roll + roll_t, pitch +
//   pitch_t, yaw)''):
//     f = a + alpha x r + g (pitch + pitch_t, -(roll + roll_t), 0)
//   simulator angular velocity  w = (roll + roll_t, pitch + pitch_t, yaw)'
//   perceived motion: the canal model H_c on w and the otolith model H_o on f,
//   per axis (cueing/perception.h), discretised exactly for a zero-order hold,
//   as state-space blocks inside the model.
// The tilt DOFs carry the sustained specific force; their rate is a
// constraint (`limits.tilt_rate`), their angle adds to the rotational DOF of
// the same axis, whose own rate is free. The tilt rate must be below the
// rotation threshold of the perception file the cost uses (the lower of its
// roll and pitch thresholds), so the tilt is not felt as rotation: a larger
// `limits.tilt_rate` is refused at load; without the key it is 0.8 times that
// threshold (2.0 deg/s in the shipped files: 0.0279 rad/s, 1.6 deg/s).
//
// Inputs: 8 accelerations (m/s^2, rad/s^2), constant over each of N control
// steps of `step_s` (move blocking); the cost is evaluated every tick.
// Cost over the horizon T = N step_s (integrals, in SI):
//   sum_t dt [ sum_a w_p,a (y_sim,a - y_ac,a)^2            perceived error
//              + sum_i w_q,i q_i^2 + w_v,i v_i^2 ]          return to neutral
//   + sum_k step_s sum_j w_u,j a_j,k^2                      input
//   + sum_k sum_j w_du,j (a_j,k - a_j,k-1)^2 / step_s        input rate
// with y_ac the aircraft's perceived motion predicted by the reference
// (`reference.mode`): held (the current aircraft input stays constant),
// decay (it decays to 0 with time constant tau_s), oracle (the aircraft input
// of the coming ticks read from the recorded motion file `reference.file`,
// offline only: tick k of the chain is row k of the file, at the chain's
// period; a tick whose input is not the file's row falls back to held and is
// counted in oracle_mismatches).
// Constraints at the end of every control step:
//   |pose_i| <= position_i, |pose_dot_i| <= velocity_i, |a_j| <= acceleration_j,
//   |roll_t|, |pitch_t| <= tilt_angle, |roll_t_dot|, |pitch_t_dot| <= tilt_rate,
//   leg lengths  l0 + J0 pose in [leg_min + leg_margin, leg_max - leg_margin],
//   leg speeds   |J0 pose_dot| <= leg_speed_max - leg_speed_margin,
// with J0 the IK Jacobian at neutral (the margins cover its linearisation
// error over the workspace), and at the horizon's end the stoppability row
//   |q_i + v_i velocity_i / (2 acceleration_i)| <= position_i
// (a linear bound of q + v^2/(2 a_max)), so the plan can always brake.
// A solve that does not converge within `solver.max_iter` iterations falls
// back to the previous plan shifted by one tick (then to braking at the
// acceleration limits once it runs out); fallbacks are counted, and
// `solver.fault_ticks` consecutive ones latch fault() (until Reset()): the
// fallback has persisted, the caller's fault.
//
// YAML (config/washout/mpc.yaml; unknown keys are errors; file paths are
// relative to the chain file):
//   type: mpc
//   platform: ../platform/simona.yaml
//   perception: ../perception/telban-cardullo-2005.yaml
//   pilot_reference_point: {cabin: [0, 0, -1]}   # m; `aircraft` must be 0 (the
//                                      #   input is the motion at the pilot's point)
//   horizon: {steps: 10, step_s: 0.1}
//   reference: {mode: held}            # held | decay (+ tau_s) | oracle (+ file,
//                                      #   specific_force: total|incremental when
//                                      #   the file's header comment does not say)
//   weights:
//     perceived: {fx, fy, fz, p, q, r}          # per (m/s^2)^2 s, (rad/s)^2 s
//     position: {x, y, z, roll, pitch, yaw}     # per m^2 s, rad^2 s
//     velocity: {x, ..., yaw}
//     input: {x, y, z, roll, pitch, yaw, roll_t, pitch_t}
//     input_rate: {x, ..., pitch_t}
//   limits:
//     position: {x, ..., yaw}  velocity: {...}  acceleration: {x, ..., pitch_t}
//     tilt_angle, tilt_rate (< the rotation threshold), leg_margin, leg_speed_margin
//   solver: {max_iter: 40, eps_abs: 1.0e-5, fault_ticks: 50}
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "cybercue/io/yaml_reader.h"
#include "cybercue/signal/lti.h"
#include "cybercue/washout/chain.h"

namespace cybercue::mpc {

inline constexpr int kDofs = 6;    // x y z roll pitch yaw
inline constexpr int kInputs = 8;  // the 6 DOFs, roll_t, pitch_t
inline constexpr int kAxes = 6;    // perceived fx fy fz p q r

enum class Reference { kHeld, kDecay, kOracle };

struct MpcSpec {
  std::string source;  // file, for messages
  // Perception (cueing/perception.h): the canal model on p q r, the otolith
  // model on fx fy fz.
  signal::TransferFunction canal, otolith;
  // Platform: leg range and speed, and the IK Jacobian at neutral (dl/dq).
  double leg_min = 0.0, leg_max = 0.0, leg_speed_max = 0.0;  // m, m/s
  Eigen::Matrix<double, 6, 1> neutral_legs = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> jacobian = Eigen::Matrix<double, 6, 6>::Zero();
  // m, platform frame: the pilot's head from the platform origin, where the
  // simulator's specific force is modelled (the chain file's
  // pilot_reference_point.cabin; `cue` and `omct` evaluate it there too).
  Eigen::Vector3d cabin_point = Eigen::Vector3d::Zero();
  int steps = 10;       // N
  double step_s = 0.1;  // s, a multiple of the chain's dt
  Reference reference = Reference::kHeld;
  double tau_s = 1.0;  // s, decay
  // oracle: the aircraft input (fx fy fz minus level 1 g, p q r; SI) of every
  // row of the recorded file, one column per row, sampled at oracle_dt.
  std::string oracle_file;
  std::shared_ptr<const Eigen::Matrix<double, 6, Eigen::Dynamic>> oracle;
  double oracle_dt = 0.0;  // s
  std::array<double, kAxes> w_perceived{1, 1, 1, 10, 10, 10};
  std::array<double, kDofs> w_position{0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  std::array<double, kDofs> w_velocity{0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  std::array<double, kInputs> w_input{1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3};
  std::array<double, kInputs> w_input_rate{1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4};
  std::array<double, kDofs> position{0.4, 0.4, 0.3, 0.3, 0.3, 0.4};      // m, rad
  std::array<double, kDofs> velocity{0.8, 0.8, 0.6, 0.5, 0.5, 0.5};      // m/s, rad/s
  std::array<double, kInputs> acceleration{5, 5, 5, 3, 3, 3, 0.5, 0.5};  // m/s^2, rad/s^2
  double tilt_angle = 0.3;                                               // rad
  double tilt_rate = 0.8 * 2.0 * 3.14159265358979323846 / 180.0;         // rad/s (1.6 deg/s)
  // rad/s: the lower of the perception file's roll and pitch rotation
  // thresholds; tilt_rate must be below it. 0: unchecked (a spec built in
  // code without a perception file; the YAML loader always sets it).
  double rotation_threshold = 0.0;
  double leg_margin = 0.05;       // m
  double leg_speed_margin = 0.1;  // m/s
  int max_iter = 40;
  double eps_abs = 1e-5;
  int fault_ticks = 50;
  // Throws InputError "<source>: <key>: <problem>" (negative weights,
  // a horizon of 0, limits infeasible at neutral, ...).
  void Validate() const;
};

struct MpcCounters {
  std::uint64_t ticks = 0;
  std::uint64_t solves_ok = 0;
  std::uint64_t infeasible_solves = 0;  // solved as the closest feasible problem
  std::uint64_t fallbacks = 0;          // ticks that used the shifted previous plan
  std::uint64_t consecutive_fallbacks = 0;
  std::uint64_t max_iterations = 0;     // largest iteration count of a solve
  std::uint64_t oracle_mismatches = 0;  // oracle ticks whose input was not the file's row
  bool fault = false;                   // fault_ticks consecutive fallbacks (latched)
};

class MpcPlanner final : public washout::PoseStage {
 public:
  // Allocates every matrix, builds the condensed prediction and the QP
  // (factorised once). Throws InputError for a bad spec, or when step_s is not
  // a multiple of dt.
  MpcPlanner(const MpcSpec& spec, double dt);
  ~MpcPlanner() override;
  MpcPlanner(const MpcPlanner&) = delete;
  MpcPlanner& operator=(const MpcPlanner&) = delete;

  void Reset() noexcept override;
  // One tick: updates the aircraft's perceived motion, predicts the reference,
  // writes the QP's g, l, u in place and solves (warm start, capped
  // iterations), applies the first acceleration. Runs in the tick: no
  // allocation, no locks.
  washout::Pose Step(const washout::AircraftMotion& in) noexcept override;
  bool Active() const noexcept override { return active_; }
  // The persistent-fallback fault, fault(): the host's washout_planner fault.
  bool Fault() const noexcept override { return counters_.fault; }
  std::uint64_t Fallbacks() const noexcept override { return counters_.fallbacks; }

  // Safe to read every tick (no allocation, no lock).
  const MpcCounters& counters() const noexcept { return counters_; }
  // True once solver.fault_ticks consecutive ticks have fallen back to the
  // shifted plan (latched until Reset()).
  bool fault() const noexcept { return counters_.fault; }
  std::uint64_t consecutive_fallbacks() const noexcept { return counters_.consecutive_fallbacks; }
  int fault_ticks() const noexcept { return spec_.fault_ticks; }
  // The model's state after the last Step(): pose velocity (SI) and the
  // simulator's perceived motion (fx fy fz p q r), and the aircraft's.
  washout::Pose velocity() const;
  Eigen::Matrix<double, kAxes, 1> perceived_sim() const { return y_sim_; }
  Eigen::Matrix<double, kAxes, 1> perceived_aircraft() const { return y_ac_; }
  // The tilt DOFs' rates (roll_t, pitch_t; rad/s) after the last Step().
  Eigen::Vector2d tilt_rate() const;
  // The last applied accelerations (8).
  Eigen::Matrix<double, kInputs, 1> acceleration() const { return u_applied_; }
  int variables() const { return nu_; }
  int constraints() const { return nc_; }
  int horizon_ticks() const { return T_; }
  // For tests: solves the QP without constraints (H U = -g) for the current
  // state and reference, and returns the first control step (8).
  Eigen::VectorXd UnconstrainedFirstMove(const washout::AircraftMotion& in) const;
  // For tests: the QP's first move of the last Step() (before any fallback).
  const Eigen::VectorXd& last_solution() const { return sol_; }

 private:
  struct Impl;
  // The constructor's stages (mpc.cpp), in order; each fills part of impl_.
  int BuildModel();
  void Predict(Eigen::MatrixXd* Phi, Eigen::MatrixXd* Gam) const;
  void BuildCosts(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gam);
  void BuildConstraints(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gam);
  void AllocateWorkspace(int perception_states);
  void SetUpQp();
  // The reference's aircraft input at horizon tick t (mpc.cpp); in the tick.
  void ReferenceInput(int t, const Eigen::VectorXd& now, Eigen::Index oracle_row, Eigen::VectorXd* out) const noexcept;
  // This tick's row of the oracle's recording, or -1 (not an oracle, past its
  // end, or the input is not the row's); in the tick.
  Eigen::Index OracleRow(const Eigen::VectorXd& now) const noexcept;
  std::unique_ptr<Impl> impl_;
  MpcSpec spec_;
  double dt_;
  int m_ = 1, N_ = 1, T_ = 1, nx_ = 0, nu_ = 0, nc_ = 0;
  MpcCounters counters_;
  bool active_ = false;
  Eigen::Matrix<double, kAxes, 1> y_sim_ = Eigen::Matrix<double, kAxes, 1>::Zero();
  Eigen::Matrix<double, kAxes, 1> y_ac_ = Eigen::Matrix<double, kAxes, 1>::Zero();
  Eigen::Matrix<double, kInputs, 1> u_applied_ = Eigen::Matrix<double, kInputs, 1>::Zero();
  Eigen::VectorXd sol_;
};

class MpcFactory final : public washout::PoseStageFactory {
 public:
  explicit MpcFactory(MpcSpec spec) : spec_(std::move(spec)) {}
  std::unique_ptr<washout::PoseStage> Build(double dt, washout::Hold hold) const override;
  const MpcSpec& spec() const { return spec_; }

 private:
  MpcSpec spec_;
};

// Reads a `type: mpc` chain file's map (the header's keys) into a spec;
// InputError "<file>:<line>: <key>: <problem>".
MpcSpec MpcSpecFromYaml(io::YamlMap& map);
// A chain spec whose stage is the MPC planner of the map.
washout::ChainSpec MpcChainFromYaml(io::YamlMap& map);
// Registers `type: mpc` with the chain file loader (config/chain_file.h).
void RegisterMpcChainType();
// The MPC planner of a chain, or null when it is not an MPC chain.
const MpcPlanner* PlannerOf(const washout::WashoutChain& chain);
// The persistent-fallback fault of a chain: true when it is an MPC chain whose
// planner has latched fault() (solver.fault_ticks consecutive fallbacks);
// false for any other chain. Runs in the tick: no allocation, no lock.
bool FallbackFault(const washout::WashoutChain& chain) noexcept;

}  // namespace cybercue::mpc
