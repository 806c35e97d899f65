#include "cybercue/mpc/mpc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <proxsuite/linalg/dense/core.hpp>

// ProxQP 0.8's dense LDLT row/column insertion (several constraints entering
// the active set at once) updates its factor with
//   dst += factor * lhs * rhs   (util::noalias_mul_add)
// on strided maps. When dst has one row or one column, Eigen 3.4 runs that
// product as a GEMV that evaluates factor * rhs into a heap temporary: an
// allocation inside the tick (seen on the allocation test's input). This
// explicit specialization, for the one map type the solver passes, does those
// shapes as plain loops (no temporary) and the rest exactly as ProxQP does.
// It must be declared before dense.hpp instantiates the solver.
namespace proxsuite::linalg::dense::_detail {
using MpcMapMut = Eigen::Map<Eigen::MatrixXd, Eigen::Unaligned, Eigen::Stride<Eigen::Dynamic, 1>>;
using MpcMap = Eigen::Map<const Eigen::MatrixXd, Eigen::Unaligned, Eigen::Stride<Eigen::Dynamic, 1>>;
template <>
inline void noalias_mul_add_impl<MpcMapMut, MpcMap, MpcMap, double>(MpcMapMut dst, MpcMap lhs, MpcMap rhs,
                                                                    double factor) {
  const isize nrows = dst.rows(), ncols = dst.cols(), depth = lhs.cols();
  if (nrows == 0 || ncols == 0 || depth == 0) return;
  if (nrows == 1 || ncols == 1) {
    for (isize j = 0; j < ncols; ++j)
      for (isize k = 0; k < depth; ++k) {
        const double b = factor * rhs(k, j);
        for (isize i = 0; i < nrows; ++i) dst(i, j) += lhs(i, k) * b;
      }
    return;
  }
  dst.noalias() += factor * (lhs * rhs);
}
}  // namespace proxsuite::linalg::dense::_detail

#include <proxsuite/proxqp/dense/dense.hpp>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/error.h"
#include "cybercue/io/number.h"
#include "cybercue/platform/stewart.h"

namespace cybercue::mpc {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace pq = proxsuite::proxqp;

// The platform's model states before the perception states: 6 DOFs (position,
// velocity) and the 2 tilt-coordination DOFs (angle, rate).
constexpr int kPerc = 16;

// A SISO transfer function as a discrete state space, exact for an input held
// constant over each sample (zero-order hold):
//   z+ = Ad z + Bd u,   y = Cd z+ + Dd u    (y after the sample's input).
struct DiscreteSs {
  MatrixXd Ad;
  VectorXd Bd;
  Eigen::RowVectorXd C;
  double D = 0.0;
  int n() const { return static_cast<int>(Ad.rows()); }
};

DiscreteSs Discretise(const signal::TransferFunction& tf, double dt) {
  const int n = static_cast<int>(tf.den.size()) - 1;
  std::vector<double> a(tf.den), b(tf.num);
  const double a0 = a[0];
  for (auto& v : a) v /= a0;
  for (auto& v : b) v /= a0;
  while (static_cast<int>(b.size()) < n + 1) b.insert(b.begin(), 0.0);
  // Controllable canonical form: x1' = x2, ..., xn' = -a_n x1 - ... - a_1 xn + u.
  MatrixXd A = MatrixXd::Zero(n, n);
  VectorXd B = VectorXd::Zero(n);
  Eigen::RowVectorXd C(n);
  const double D = b[0];
  for (int i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    A(n - 1, i) = -a[static_cast<size_t>(n - i)];
    C(i) = b[static_cast<size_t>(n - i)] - a[static_cast<size_t>(n - i)] * D;
  }
  if (n > 0) B(n - 1) = 1.0;
  // [Ad Bd; 0 1] = exp([A B; 0 0] dt)
  MatrixXd M = MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A * dt;
  M.topRightCorner(n, 1) = B * dt;
  const MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, 1), C, D};
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Output rows of the model, per tick.
constexpr int kYPerc = 0, kYPos = 6, kYVel = 12, kYTiltPos = 18, kYTiltVel = 20, kNy = 22;

}  // namespace

void MpcSpec::Validate() const {
  auto fail = [this](const std::string& key, const std::string& problem) {
    throw InputError(source + ": " + key + ": " + problem);
  };
  if (steps < 1) fail("horizon.steps", "must be >= 1");
  if (!(step_s > 0.0)) fail("horizon.step_s", "must be > 0");
  if (!(tau_s > 0.0)) fail("reference.tau_s", "must be > 0");
  auto nonneg = [&](const char* key, const double* w, int n) {
    for (int i = 0; i < n; ++i)
      if (!(w[i] >= 0.0) || !std::isfinite(w[i])) fail(key, "weights must be finite and >= 0");
  };
  nonneg("weights.perceived", w_perceived.data(), kAxes);
  nonneg("weights.position", w_position.data(), kDofs);
  nonneg("weights.velocity", w_velocity.data(), kDofs);
  nonneg("weights.input", w_input.data(), kInputs);
  nonneg("weights.input_rate", w_input_rate.data(), kInputs);
  double wsum = 0.0;
  for (double w : w_input) wsum += w;
  for (double w : w_input_rate) wsum += w;
  if (!(wsum > 0.0)) fail("weights.input", "input or input_rate weights must not all be 0 (the QP would be singular)");
  auto pos = [&](const char* key, const double* v, int n) {
    for (int i = 0; i < n; ++i)
      if (!(v[i] > 0.0)) fail(key, "limits must be > 0 (0 at neutral is infeasible)");
  };
  pos("limits.position", position.data(), kDofs);
  for (int i = 0; i < kDofs; ++i) {
    double a = acceleration[static_cast<size_t>(i)];
    if (i == 3 || i == 4) a += acceleration[static_cast<size_t>(i + 3)];
    if (!(position[static_cast<size_t>(i)] > a * step_s * step_s / 8.0))
      fail("limits.position",
           "below the control step's overshoot margin acceleration step_s^2 / 8: infeasible at neutral");
  }
  pos("limits.velocity", velocity.data(), kDofs);
  pos("limits.acceleration", acceleration.data(), kInputs);
  if (!(tilt_angle > 0.0)) fail("limits.tilt_angle", "must be > 0");
  if (!(tilt_rate > 0.0)) fail("limits.tilt_rate", "must be > 0");
  if (rotation_threshold > 0.0 && !(tilt_rate < rotation_threshold))
    fail("limits.tilt_rate", io::FormatNumber(tilt_rate, io::General(4)) + " rad/s (" +
                                 io::FormatNumber(tilt_rate * kRadToDeg, io::General(4)) +
                                 " deg/s) is not below the perception file's rotation threshold " +
                                 io::FormatNumber(rotation_threshold, io::General(4)) + " rad/s (" +
                                 io::FormatNumber(rotation_threshold * kRadToDeg, io::General(4)) +
                                 " deg/s, the lower of roll and pitch): the tilt would be felt as rotation");
  if (reference == Reference::kOracle) {
    if (!oracle || oracle->cols() < 1) fail("reference.file", "the oracle has no recorded motion");
    if (!(oracle_dt > 0.0)) fail("reference.file", "the recording's sample period must be > 0");
    if (!oracle->allFinite()) fail("reference.file", "the recording has a non-finite value");
  }
  if (!(leg_margin >= 0.0)) fail("limits.leg_margin", "must be >= 0");
  if (!(leg_speed_margin >= 0.0)) fail("limits.leg_speed_margin", "must be >= 0");
  for (int i = 0; i < 6; ++i)
    if (!(neutral_legs[i] > leg_min + leg_margin && neutral_legs[i] < leg_max - leg_margin))
      fail("limits.leg_margin",
           "the neutral legs are outside [leg_min + margin, leg_max - margin]: infeasible at neutral");
  if (!(leg_speed_max - leg_speed_margin > 0.0))
    fail("limits.leg_speed_margin", "must be below the platform's leg_speed_max");
  if (max_iter < 1) fail("solver.max_iter", "must be >= 1");
  if (!(eps_abs > 0.0)) fail("solver.eps_abs", "must be > 0");
  if (fault_ticks < 1) fail("solver.fault_ticks", "must be >= 1");
  // Budget estimate: a dense ProxQP solve costs about (n^2 m) flops per
  // iteration (n variables, m rows); 8 N variables and 36 N rows. Past
  // N = 40 (320 variables) the p99 on these machines exceeds 2 ms.
  if (steps > 40)
    fail("horizon.steps", "more than 40 control steps (" + std::to_string(8 * steps) +
                              " QP variables) cannot meet the 2 ms tick budget");
}

struct MpcPlanner::Impl {
  // Model: x+ = A x + B u, y = Cy x + Dy u (y after the tick's input).
  MatrixXd A, B, Cy, Dy;
  // Perception alone (aircraft reference): z+ = Ap z + Bp s, y = Cp z+ + Dp s.
  MatrixXd Ap, Bp, Cp, Dp;
  // Condensed: costs and constraints as functions of U (nu) and x0 (nx).
  MatrixXd H, M, Gr;      // H: nu x nu; g = M x0 - Gr r + rate term
  MatrixXd Ccon, Phicon;  // constraint rows: Ccon U + Phicon x0 in [lo, hi]
  VectorXd lo, hi;
  VectorXd x, z_ac, z_tmp, z_pred, z_commit, s_ac, s_k, r, g, l, u, x_tmp, y_tmp, plan_tick, warm;
  MatrixXd plan;                                                     // kInputs x T: the last solved plan, per tick
  const Eigen::Matrix<double, 6, Eigen::Dynamic>* oracle = nullptr;  // spec_.oracle's, or null
  int plan_index = 0;                                                // ticks since the plan was made
  bool plan_valid = false;
  double du_prev_w[kInputs]{};
  std::optional<pq::dense::QP<double>> qp;
};

MpcPlanner::~MpcPlanner() = default;

MpcPlanner::MpcPlanner(const MpcSpec& spec, double dt) : impl_(std::make_unique<Impl>()), spec_(spec), dt_(dt) {
  spec_.Validate();
  const double ratio = spec.step_s / dt;
  m_ = static_cast<int>(std::lround(ratio));
  if (m_ < 1 || std::abs(ratio - m_) > 1e-9 * ratio)
    throw InputError(spec.source + ": horizon.step_s: " + std::to_string(spec.step_s) +
                     " s is not a multiple of the chain's period " + std::to_string(dt) + " s");
  N_ = spec.steps;
  T_ = N_ * m_;
  if (spec_.reference == Reference::kOracle) {
    // The oracle indexes the recording by tick: it must be at the chain's rate.
    if (std::abs(spec_.oracle_dt - dt) > 1e-6 * dt)
      throw InputError(spec.source + ": reference.file: the recording's period " +
                       io::FormatNumber(spec_.oracle_dt, io::General(4)) + " s is not the chain's " +
                       io::FormatNumber(dt, io::General(4)) + " s (the oracle reads row k at tick k)");
    impl_->oracle = spec_.oracle.get();
  }
  const int np = BuildModel();
  // Stacked predictions: Y = Phi x0 + Gamma U (kNy T rows).
  MatrixXd Phi(kNy * T_, nx_), Gam = MatrixXd::Zero(kNy * T_, nu_);
  Predict(&Phi, &Gam);
  BuildCosts(Phi, Gam);
  BuildConstraints(Phi, Gam);
  AllocateWorkspace(np);
  SetUpQp();
  Reset();
}

// The perception filters discretised for the tick; the perception block alone
// (Ap, Bp, Cp, Dp); then the whole model (A, B, Cy, Dy) column by column from
// its linear step. Sets nx_ and nu_; returns the perception states.
int MpcPlanner::BuildModel() {
  const MpcSpec& spec = spec_;
  const double dt = dt_;
  Impl& I = *impl_;
  DiscreteSs oto, can;
  try {
    oto = Discretise(spec.otolith, dt);
    can = Discretise(spec.canal, dt);
  } catch (const std::exception& e) {
    throw InputError(spec.source + ": perception: " + e.what());
  }
  const int no = oto.n(), nc = can.n();
  const int np = 3 * no + 3 * nc;
  nx_ = kPerc + np;
  nu_ = kInputs * N_;
  // The perception block alone.
  I.Ap = MatrixXd::Zero(np, np);
  I.Bp = MatrixXd::Zero(np, kAxes);
  I.Cp = MatrixXd::Zero(kAxes, np);
  I.Dp = MatrixXd::Zero(kAxes, kAxes);
  for (int a = 0; a < kAxes; ++a) {
    const DiscreteSs& f = a < 3 ? oto : can;
    const int off = a < 3 ? a * no : 3 * no + (a - 3) * nc;
    const int n = f.n();
    I.Ap.block(off, off, n, n) = f.Ad;
    I.Bp.block(off, a, n, 1) = f.Bd;
    // y = C z+ + D s = C Ad z + (C Bd + D) s: kept as (C, D) on z+.
    I.Cp.block(a, off, 1, n) = f.C;
    I.Dp(a, a) = f.D;
  }
  // The full model, column by column from its linear step.
  const double g = kGravity;
  auto step = [&](const VectorXd& x, const VectorXd& u, VectorXd* xn, VectorXd* y) {
    xn->setZero(nx_);
    y->setZero(kNy);
    // Platform: 6 DOFs (states 0..5 pos, 6..11 vel), 2 tilt DOFs (12, 13 pos; 14, 15 vel).
    for (int i = 0; i < 6; ++i) {
      (*xn)(i) = x(i) + dt * x(6 + i) + 0.5 * dt * dt * u(i);
      (*xn)(6 + i) = x(6 + i) + dt * u(i);
    }
    for (int j = 0; j < 2; ++j) {
      (*xn)(12 + j) = x(12 + j) + dt * x(14 + j) + 0.5 * dt * dt * u(6 + j);
      (*xn)(14 + j) = x(14 + j) + dt * u(6 + j);
    }
    Eigen::Matrix<double, 6, 1> pose, vel;
    for (int i = 0; i < 6; ++i) {
      pose(i) = (*xn)(i);
      vel(i) = (*xn)(6 + i);
    }
    pose(3) += (*xn)(12);
    pose(4) += (*xn)(13);
    vel(3) += (*xn)(14);
    vel(4) += (*xn)(15);
    // Rotational acceleration at the pilot's point: alpha x r (the centripetal
    // part is second order, dropped with the rest of the linearisation).
    const Eigen::Vector3d alpha(u(3) + u(6), u(4) + u(7), u(5));
    const Eigen::Vector3d lever = alpha.cross(spec.cabin_point);
    VectorXd s(kAxes);
    s << u(0) + lever(0) + g * pose(4), u(1) + lever(1) - g * pose(3), u(2) + lever(2), vel(3), vel(4), vel(5);
    const VectorXd zp = x.segment(kPerc, np);
    const VectorXd zn = I.Ap * zp + I.Bp * s;
    xn->segment(kPerc, np) = zn;
    y->segment(kYPerc, 6) = I.Cp * zn + I.Dp * s;
    y->segment(kYPos, 6) = pose;
    y->segment(kYVel, 6) = vel;
    y->segment(kYTiltPos, 2) = xn->segment(12, 2);
    y->segment(kYTiltVel, 2) = xn->segment(14, 2);
  };
  I.A.resize(nx_, nx_);
  I.B.resize(nx_, kInputs);
  I.Cy.resize(kNy, nx_);
  I.Dy.resize(kNy, kInputs);
  {
    VectorXd xn, y;
    const VectorXd u0 = VectorXd::Zero(kInputs), x0 = VectorXd::Zero(nx_);
    for (int j = 0; j < nx_; ++j) {
      step(VectorXd::Unit(nx_, j), u0, &xn, &y);
      I.A.col(j) = xn;
      I.Cy.col(j) = y;
    }
    for (int j = 0; j < kInputs; ++j) {
      step(x0, VectorXd::Unit(kInputs, j), &xn, &y);
      I.B.col(j) = xn;
      I.Dy.col(j) = y;
    }
  }
  return np;
}

// Y = Phi x0 + Gamma U over the T ticks of the horizon (kNy rows per tick).
void MpcPlanner::Predict(MatrixXd* Phi_out, MatrixXd* Gam_out) const {
  const Impl& I = *impl_;
  MatrixXd& Phi = *Phi_out;
  MatrixXd& Gam = *Gam_out;
  {
    MatrixXd X = MatrixXd::Identity(nx_, nx_);
    for (int t = 0; t < T_; ++t) {
      Phi.middleRows(kNy * t, kNy) = I.Cy * X;
      X = I.A * X;
    }
    // Response to a unit input of channel j held over control step k.
    for (int k = 0; k < N_; ++k)
      for (int j = 0; j < kInputs; ++j) {
        VectorXd xs = VectorXd::Zero(nx_);
        for (int t = k * m_; t < T_; ++t) {
          const double uj = t < (k + 1) * m_ ? 1.0 : 0.0;
          Gam.block(kNy * t, kInputs * k + j, kNy, 1) = I.Cy * xs + I.Dy.col(j) * uj;
          xs = I.A * xs + I.B.col(j) * uj;
        }
      }
  }
}

// The condensed cost: H, M, Gr (g = M x0 - Gr r + the input-rate term).
void MpcPlanner::BuildCosts(const MatrixXd& Phi, const MatrixXd& Gam) {
  Impl& I = *impl_;
  const MpcSpec& spec = spec_;
  const double dt = dt_;
  VectorXd w(kNy * T_);
  for (int t = 0; t < T_; ++t) {
    for (int a = 0; a < 6; ++a) {
      w(kNy * t + kYPerc + a) = dt * spec.w_perceived[static_cast<size_t>(a)];
      w(kNy * t + kYPos + a) = dt * spec.w_position[static_cast<size_t>(a)];
      w(kNy * t + kYVel + a) = dt * spec.w_velocity[static_cast<size_t>(a)];
    }
    for (int a = 0; a < 4; ++a) w(kNy * t + kYTiltPos + a) = 0.0;
  }
  const MatrixXd WG = w.asDiagonal() * Gam;
  I.H = Gam.transpose() * WG;
  I.M = WG.transpose() * Phi;
  I.Gr.resize(nu_, kAxes * T_);
  for (int t = 0; t < T_; ++t) I.Gr.middleCols(kAxes * t, kAxes) = WG.middleRows(kNy * t + kYPerc, kAxes).transpose();
  for (int k = 0; k < N_; ++k)
    for (int j = 0; j < kInputs; ++j) {
      const int c = kInputs * k + j;
      I.H(c, c) += spec.step_s * spec.w_input[static_cast<size_t>(j)];
      const double wd = spec.w_input_rate[static_cast<size_t>(j)] / spec.step_s;
      I.H(c, c) += wd;  // (U_k - U_{k-1})^2, U_{-1} the applied input
      if (k + 1 < N_) {
        I.H(c, c) += wd;
        I.H(c, c + kInputs) -= wd;
        I.H(c + kInputs, c) -= wd;
      }
      I.du_prev_w[j] = wd;
    }
  I.H = 0.5 * (I.H + I.H.transpose());  // the 1/2 x'Hx + g'x convention of the QP
}

// The constraint rows Ccon U + Phicon x0 in [lo, hi]: per control-step end,
// the final stoppability rows, and the applied tick itself.
void MpcPlanner::BuildConstraints(const MatrixXd& Phi, const MatrixXd& Gam) {
  Impl& I = *impl_;
  const MpcSpec& spec = spec_;
  // Constraint rows per control step end (36) plus the final stoppability rows (6).
  const int rows_per = 36;
  const int first_rows = 24;  // the applied tick itself: pose, pose rate, legs, leg speeds
  nc_ = rows_per * N_ + 6 + first_rows;
  I.Ccon = MatrixXd::Zero(nc_, nu_);
  I.Phicon = MatrixXd::Zero(nc_, nx_);
  I.lo.resize(nc_);
  I.hi.resize(nc_);
  const double tilt_lim[4] = {spec.tilt_angle, spec.tilt_angle, spec.tilt_rate, spec.tilt_rate};
  for (int k = 0; k < N_; ++k) {
    const int t = (k + 1) * m_ - 1;
    const int r0 = rows_per * k;
    auto Yrow = [&](int yrow) { return kNy * t + yrow; };
    for (int i = 0; i < 6; ++i) {
      I.Ccon.row(r0 + i) = Gam.row(Yrow(kYPos + i));
      I.Phicon.row(r0 + i) = Phi.row(Yrow(kYPos + i));
      // Tightened by the most a parabola between two control-step ends can
      // overshoot them (a_max step^2 / 8), so every tick of the plan stays
      // inside the bound and its shift is feasible for the next tick's rows.
      double a_max = spec.acceleration[static_cast<size_t>(i)];
      if (i == 3 || i == 4) a_max += spec.acceleration[static_cast<size_t>(i + 3)];
      I.hi(r0 + i) = spec.position[static_cast<size_t>(i)] - a_max * spec.step_s * spec.step_s / 8.0;
      I.Ccon.row(r0 + 6 + i) = Gam.row(Yrow(kYVel + i));
      I.Phicon.row(r0 + 6 + i) = Phi.row(Yrow(kYVel + i));
      I.hi(r0 + 6 + i) = spec.velocity[static_cast<size_t>(i)];
    }
    for (int i = 0; i < 4; ++i) {
      I.Ccon.row(r0 + 12 + i) = Gam.row(Yrow(kYTiltPos + i));
      I.Phicon.row(r0 + 12 + i) = Phi.row(Yrow(kYTiltPos + i));
      I.hi(r0 + 12 + i) = tilt_lim[i];
    }
    I.lo.segment(r0, 16) = -I.hi.segment(r0, 16);
    // Legs: l0 + J0 pose in [min + margin, max - margin]; speeds J0 pose_dot.
    const MatrixXd& J = spec.jacobian;
    I.Ccon.middleRows(r0 + 16, 6) = J * Gam.middleRows(Yrow(kYPos), 6);
    I.Phicon.middleRows(r0 + 16, 6) = J * Phi.middleRows(Yrow(kYPos), 6);
    for (int i = 0; i < 6; ++i) {
      I.lo(r0 + 16 + i) = spec.leg_min + spec.leg_margin - spec.neutral_legs[i];
      I.hi(r0 + 16 + i) = spec.leg_max - spec.leg_margin - spec.neutral_legs[i];
    }
    I.Ccon.middleRows(r0 + 22, 6) = J * Gam.middleRows(Yrow(kYVel), 6);
    I.Phicon.middleRows(r0 + 22, 6) = J * Phi.middleRows(Yrow(kYVel), 6);
    I.hi.segment(r0 + 22, 6).setConstant(spec.leg_speed_max - spec.leg_speed_margin);
    I.lo.segment(r0 + 22, 6) = -I.hi.segment(r0 + 22, 6);
    for (int j = 0; j < kInputs; ++j) {
      I.Ccon(r0 + 28 + j, kInputs * k + j) = 1.0;
      I.hi(r0 + 28 + j) = spec.acceleration[static_cast<size_t>(j)];
      I.lo(r0 + 28 + j) = -spec.acceleration[static_cast<size_t>(j)];
    }
  }
  {
    const int t = T_ - 1, r0 = rows_per * N_;
    for (int i = 0; i < 6; ++i) {
      const double c = spec.velocity[static_cast<size_t>(i)] / (2.0 * spec.acceleration[static_cast<size_t>(i)]);
      I.Ccon.row(r0 + i) = Gam.row(kNy * t + kYPos + i) + c * Gam.row(kNy * t + kYVel + i);
      I.Phicon.row(r0 + i) = Phi.row(kNy * t + kYPos + i) + c * Phi.row(kNy * t + kYVel + i);
      I.hi(r0 + i) = spec.position[static_cast<size_t>(i)];
      I.lo(r0 + i) = -spec.position[static_cast<size_t>(i)];
    }
  }
  {
    // Tick 0 is what Step() applies: its pose, rates and legs are bound
    // exactly (the control-step rows bound the plan only at block ends).
    const int r0 = rows_per * N_ + 6;
    for (int i = 0; i < 6; ++i) {
      I.Ccon.row(r0 + i) = Gam.row(kYPos + i);
      I.Phicon.row(r0 + i) = Phi.row(kYPos + i);
      I.hi(r0 + i) = spec.position[static_cast<size_t>(i)];
      I.Ccon.row(r0 + 6 + i) = Gam.row(kYVel + i);
      I.Phicon.row(r0 + 6 + i) = Phi.row(kYVel + i);
      I.hi(r0 + 6 + i) = spec.velocity[static_cast<size_t>(i)];
    }
    I.lo.segment(r0, 12) = -I.hi.segment(r0, 12);
    const MatrixXd& J = spec.jacobian;
    I.Ccon.middleRows(r0 + 12, 6) = J * Gam.middleRows(kYPos, 6);
    I.Phicon.middleRows(r0 + 12, 6) = J * Phi.middleRows(kYPos, 6);
    I.Ccon.middleRows(r0 + 18, 6) = J * Gam.middleRows(kYVel, 6);
    I.Phicon.middleRows(r0 + 18, 6) = J * Phi.middleRows(kYVel, 6);
    for (int i = 0; i < 6; ++i) {
      I.lo(r0 + 12 + i) = spec.leg_min + spec.leg_margin - spec.neutral_legs[i];
      I.hi(r0 + 12 + i) = spec.leg_max - spec.leg_margin - spec.neutral_legs[i];
      I.hi(r0 + 18 + i) = spec.leg_speed_max - spec.leg_speed_margin;
      I.lo(r0 + 18 + i) = -I.hi(r0 + 18 + i);
    }
  }
}

// Every vector Step() uses, sized once here (the tick allocates nothing).
void MpcPlanner::AllocateWorkspace(int np) {
  Impl& I = *impl_;
  I.x = VectorXd::Zero(nx_);
  I.x_tmp = VectorXd::Zero(nx_);
  I.y_tmp = VectorXd::Zero(kNy);
  I.z_ac = VectorXd::Zero(np);
  I.z_tmp = VectorXd::Zero(np);
  I.z_pred = VectorXd::Zero(np);
  I.z_commit = VectorXd::Zero(np);
  I.s_ac = VectorXd::Zero(kAxes);
  I.s_k = VectorXd::Zero(kAxes);
  I.r = VectorXd::Zero(kAxes * T_);
  I.g = VectorXd::Zero(nu_);
  I.l = I.lo;
  I.u = I.hi;
  I.plan = MatrixXd::Zero(kInputs, T_);
  I.plan_tick = VectorXd::Zero(kInputs);
  I.warm = VectorXd::Zero(nu_);
  sol_ = VectorXd::Zero(nu_);
}

void MpcPlanner::SetUpQp() {
  Impl& I = *impl_;
  const MpcSpec& spec = spec_;
  // The QP: dense, PrimalDualLDLT (automatic selection picked a backend that
  // allocates), H and C fixed, factorised once here.
  I.qp.emplace(nu_, 0, nc_, false, pq::HessianType::Dense, pq::DenseBackend::PrimalDualLDLT);
  auto& st = I.qp->settings;
  st.eps_abs = spec.eps_abs;
  st.eps_rel = 0.0;
  st.max_iter = spec.max_iter;
  st.max_iter_in = std::max<long>(spec.max_iter, 10);
  st.initial_guess = pq::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
  st.verbose = false;
  // A braking manoeuvre can leave the plan's ticks between control-step ends
  // a hair past a bound, so the next QP is infeasible by that much: ProxQP
  // then solves the closest feasible problem (least-squares violation), whose
  // result is used and counted (infeasible_solves).
  st.primal_infeasibility_solving = true;
  st.compute_timings = false;
  I.qp->init(I.H, I.g, std::nullopt, std::nullopt, I.Ccon, I.l, I.u);
  I.qp->solve();
}

void MpcPlanner::Reset() noexcept {
  Impl& I = *impl_;
  I.x.setZero();
  I.z_ac.setZero();
  I.plan.setZero();
  I.plan_index = 0;
  I.plan_valid = true;  // at rest, doing nothing is a feasible plan
  u_applied_.setZero();
  y_sim_.setZero();
  y_ac_.setZero();
  counters_ = {};
  active_ = false;
  I.qp->results.x.setZero();
  I.qp->results.z.setZero();
}

washout::Pose MpcPlanner::velocity() const {
  const Impl& I = *impl_;
  washout::Pose v = I.x.segment(6, 6);
  v(3) += I.x(14);
  v(4) += I.x(15);
  return v;
}

Eigen::Vector2d MpcPlanner::tilt_rate() const { return impl_->x.segment<2>(14); }

namespace {

// Whether the oracle's row `k` is this tick's input (within rounding): a
// recording cued at its own rate gives exactly the file's values.
bool OracleRowMatches(const Eigen::Matrix<double, 6, Eigen::Dynamic>& o, Eigen::Index k,
                      const Eigen::VectorXd& s) noexcept {
  for (int a = 0; a < kAxes; ++a)
    if (!(std::abs(o(a, k) - s(a)) <= 1e-9 * (1.0 + std::abs(s(a))))) return false;
  return true;
}

}  // namespace

// The aircraft input at horizon tick t (0 = this tick's `now`), by the
// reference mode; `oracle_row` is this tick's row of the recording, or -1 when
// the oracle does not apply (held instead). Writes `out` in place.
void MpcPlanner::ReferenceInput(int t, const Eigen::VectorXd& now, Eigen::Index oracle_row,
                                Eigen::VectorXd* out) const noexcept {
  if (oracle_row >= 0 && t > 0) {
    const auto& o = *impl_->oracle;
    *out = o.col(std::min<Eigen::Index>(oracle_row + t, o.cols() - 1));  // past its end: its last row
  } else if (spec_.reference == Reference::kDecay) {
    *out = std::exp(-t * dt_ / spec_.tau_s) * now;
  } else {
    *out = now;
  }
}

Eigen::Index MpcPlanner::OracleRow(const Eigen::VectorXd& now) const noexcept {
  if (!impl_->oracle) return -1;
  const Eigen::Index k = static_cast<Eigen::Index>(counters_.ticks) - 1;  // this tick's index
  if (k >= impl_->oracle->cols() || !OracleRowMatches(*impl_->oracle, k, now)) return -1;
  return k;
}

Eigen::VectorXd MpcPlanner::UnconstrainedFirstMove(const washout::AircraftMotion& in) const {
  // Reproduces Step()'s gradient on copies (allocates: tests only); called
  // before the Step() of the same input, so this tick is counters_.ticks.
  const Impl& I = *impl_;
  VectorXd s(kAxes), sk(kAxes);
  s << in.fx, in.fy, in.fz, in.p, in.q, in.r;
  Eigen::Index row = -1;
  if (I.oracle) {
    const Eigen::Index k = static_cast<Eigen::Index>(counters_.ticks);
    if (k < I.oracle->cols() && OracleRowMatches(*I.oracle, k, s)) row = k;
  }
  VectorXd z = I.z_ac, r(kAxes * T_);
  for (int t = 0; t < T_; ++t) {
    ReferenceInput(t, s, row, &sk);
    z = I.Ap * z + I.Bp * sk;
    r.segment(kAxes * t, kAxes) = I.Cp * z + I.Dp * sk;
  }
  VectorXd g = I.M * I.x - I.Gr * r;
  for (int j = 0; j < kInputs; ++j) g(j) -= I.du_prev_w[j] * u_applied_(j);
  const VectorXd U = I.H.ldlt().solve(-g);
  return U.head(kInputs);
}

washout::Pose MpcPlanner::Step(const washout::AircraftMotion& in) noexcept {
  Impl& I = *impl_;
  ++counters_.ticks;
  // Aircraft perceived motion: this tick's, then predicted over the horizon.
  I.s_ac << in.fx, in.fy, in.fz, in.p, in.q, in.r;
  const Eigen::Index row = OracleRow(I.s_ac);
  if (I.oracle && row < 0 && static_cast<Eigen::Index>(counters_.ticks) <= I.oracle->cols())
    ++counters_.oracle_mismatches;
  I.z_pred = I.z_ac;
  for (int t = 0; t < T_; ++t) {
    ReferenceInput(t, I.s_ac, row, &I.s_k);
    I.z_tmp.noalias() = I.Ap * I.z_pred;
    I.z_tmp.noalias() += I.Bp * I.s_k;
    I.z_pred.swap(I.z_tmp);  // swaps the buffers, no copy, no allocation
    I.r.segment(kAxes * t, kAxes).noalias() = I.Cp * I.z_pred;
    I.r.segment(kAxes * t, kAxes).noalias() += I.Dp * I.s_k;
    if (t == 0) I.z_commit = I.z_pred;  // this tick's aircraft state
  }
  y_ac_ = I.r.head(kAxes);
  I.z_ac = I.z_commit;
  // Gradient and bounds, written in place.
  I.g.noalias() = I.M * I.x;
  I.g.noalias() -= I.Gr * I.r;
  for (int j = 0; j < kInputs; ++j) I.g(j) -= I.du_prev_w[j] * u_applied_(j);
  auto& model = I.qp->model;
  model.g = I.g;
  model.l = I.lo;
  model.l.noalias() -= I.Phicon * I.x;
  model.u = I.hi;
  model.u.noalias() -= I.Phicon * I.x;
  I.qp->update(std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, false);
  I.qp->solve();
  const auto& res = I.qp->results;
  counters_.max_iterations =
      std::max<std::uint64_t>(counters_.max_iterations, static_cast<std::uint64_t>(res.info.iter));
  const bool closest = res.info.status == pq::QPSolverOutput::PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE;
  const bool ok = (res.info.status == pq::QPSolverOutput::PROXQP_SOLVED || closest) && res.x.allFinite();
  if (closest) ++counters_.infeasible_solves;
  if (ok) {
    sol_ = res.x;
    for (int t = 0; t < T_; ++t) I.plan.col(t) = res.x.segment(kInputs * (t / m_), kInputs);
    I.plan_index = 0;
    I.plan_valid = true;
    ++counters_.solves_ok;
    counters_.consecutive_fallbacks = 0;
    u_applied_ = I.plan.col(0);
    // Active when a constraint binds (a nonzero inequality multiplier).
    active_ = res.z.cwiseAbs().maxCoeff() > 1e-9;
  } else {
    // The previous plan shifted by one tick is still feasible (the model is
    // the plant); past its end, brake at the acceleration limits.
    ++counters_.fallbacks;
    ++counters_.consecutive_fallbacks;
    if (counters_.consecutive_fallbacks >= static_cast<std::uint64_t>(spec_.fault_ticks)) counters_.fault = true;
    ++I.plan_index;
    if (I.plan_index < T_) {
      u_applied_ = I.plan.col(I.plan_index);
    } else {
      for (int j = 0; j < kInputs; ++j) {
        const double v = j < 6 ? I.x(6 + j) : I.x(14 + j - 6);
        const double a = spec_.acceleration[static_cast<size_t>(j)];
        u_applied_(j) = std::clamp(-v / dt_, -a, a);
      }
    }
    active_ = true;
  }
  // Apply the first move: x = A x + B u (the planner is its own plant).
  I.x_tmp.noalias() = I.A * I.x;
  I.x_tmp.noalias() += I.B * u_applied_;
  I.y_tmp.noalias() = I.Cy * I.x;
  I.y_tmp.noalias() += I.Dy * u_applied_;
  I.x = I.x_tmp;
  y_sim_ = I.y_tmp.segment(kYPerc, kAxes);
  return I.y_tmp.segment(kYPos, 6);
}

std::unique_ptr<washout::PoseStage> MpcFactory::Build(double dt, washout::Hold) const {
  return std::make_unique<MpcPlanner>(spec_, dt);
}

namespace {

template <size_t N>
void ReadAxes(io::YamlMap& parent, const char* key, const char* const (&names)[N], std::array<double, N>* out,
              io::Range range) {
  if (!parent.Has(key)) return;
  auto m = parent.Map(key);
  for (size_t i = 0; i < N; ++i) (*out)[i] = m.Number(names[i], (*out)[i], range);
  m.Finish();
}

// pilot_reference_point, the same key as a classical chain's. The planner
// takes the aircraft motion as given (its oracle rows too), so it must
// already be the motion at the pilot's point: only the cabin point is free.
Eigen::Vector3d ReadCabinPoint(io::YamlMap& map) {
  washout::ChainSpec points;
  config::ReadPilotReferencePoint(map, &points);
  if (!points.aircraft_point.isZero())
    map.Fail("pilot_reference_point.aircraft",
             "a type: mpc chain takes the aircraft motion at the pilot's point; give [0, 0, 0] "
             "and transfer the motion before (the cabin point is supported)");
  return points.cabin_point;
}

}  // namespace

MpcSpec MpcSpecFromYaml(io::YamlMap& map) {
  MpcSpec s;
  s.source = map.file();
  (void)map.String("type");
  const std::string plat_file = io::ResolveRelative(map.String("platform"), map.file());
  const auto plat = config::LoadPlatformConfig(plat_file);
  const platform::StewartPlatform sp(plat.geometry);
  s.leg_min = plat.geometry.leg_min;
  s.leg_max = plat.geometry.leg_max;
  s.leg_speed_max = plat.geometry.leg_speed_max;
  s.neutral_legs = sp.neutral_legs();
  s.jacobian = sp.JacobianAt(washout::Pose::Zero());
  if (!map.Has("perception"))
    map.Fail("perception", "missing: the perception-model file (canals, otoliths) the cost compares");
  const std::string perc_file = io::ResolveRelative(map.String("perception"), map.file());
  const auto perc = cueing::LoadPerceptionFile(perc_file);
  s.canal = cueing::CanalTf(perc.canals);
  s.otolith = cueing::OtolithTf(perc.otoliths);
  // The tilt DOFs rotate the cabin in roll and pitch: their rate must stay
  // below what the pilot notices there.
  s.rotation_threshold = std::min(perc.rotation_threshold[0], perc.rotation_threshold[1]);
  s.tilt_rate = 0.8 * s.rotation_threshold;
  s.cabin_point = ReadCabinPoint(map);
  const io::Range nonneg = io::Range::NonNegative(), pos = io::Range::Positive();
  if (map.Has("horizon")) {
    auto h = map.Map("horizon");
    s.steps = static_cast<int>(h.Integer("steps", s.steps, io::Range::Closed(1, 40)));
    s.step_s = h.Number("step_s", s.step_s, pos);
    h.Finish();
  }
  if (map.Has("reference")) {
    auto r = map.Map("reference");
    const std::string mode = r.String("mode", "held");
    if (mode == "held") {
      s.reference = Reference::kHeld;
    } else if (mode == "decay") {
      s.reference = Reference::kDecay;
      s.tau_s = r.Number("tau_s", s.tau_s, pos);
    } else if (mode == "oracle") {
      s.reference = Reference::kOracle;
      if (!r.Has("file")) r.Fail("file", "missing: the oracle reads the recorded motion file (cue --motion's)");
      s.oracle_file = io::ResolveRelative(r.String("file"), map.file());
      cueing::MotionSeries mo;
      try {
        mo = cueing::ReadMotionCsv(s.oracle_file);
      } catch (const InputError& e) {
        r.Fail("file", e.what());
      }
      cueing::SpecificForce sf = mo.declared;
      if (r.Has("specific_force")) {
        const std::string v = r.String("specific_force");
        cueing::SpecificForce given{};
        if (!cueing::ParseSpecificForce(v, &given)) r.Fail("specific_force", "'" + v + "' is not total or incremental");
        if (sf != cueing::SpecificForce::kUndeclared && sf != given)
          r.Fail("specific_force",
                 v + " disagrees with the recording's header comment (" + cueing::SpecificForceName(sf) + ")");
        sf = given;
      }
      if (sf == cueing::SpecificForce::kUndeclared)
        r.Fail("specific_force",
               "missing: " + s.oracle_file + " does not declare its specific force (total or incremental)");
      const size_t n = mo.t.size();
      if (n < 2) r.Fail("file", s.oracle_file + " has fewer than 2 rows");
      s.oracle_dt = (mo.t.back() - mo.t.front()) / static_cast<double>(n - 1);
      // The chain's input: fz minus the level 1 g, as cue gives it.
      const double g_off = sf == cueing::SpecificForce::kTotal ? kGravity : 0.0;
      auto o = std::make_shared<Eigen::Matrix<double, 6, Eigen::Dynamic>>(6, static_cast<Eigen::Index>(n));
      for (size_t k = 0; k < n; ++k) {
        const auto c = static_cast<Eigen::Index>(k);
        (*o)(0, c) = mo.fx[k];
        (*o)(1, c) = mo.fy[k];
        (*o)(2, c) = mo.fz[k] + g_off;
        (*o)(3, c) = mo.p[k];
        (*o)(4, c) = mo.q[k];
        (*o)(5, c) = mo.r[k];
      }
      s.oracle = std::move(o);
    } else {
      r.Fail("mode", "unknown reference '" + mode + "' (held, decay, oracle)");
    }
    r.Finish();
  }
  static constexpr const char* kAx[] = {"fx", "fy", "fz", "p", "q", "r"};
  static constexpr const char* kDof[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  static constexpr const char* kIn[] = {"x", "y", "z", "roll", "pitch", "yaw", "roll_t", "pitch_t"};
  if (map.Has("weights")) {
    auto w = map.Map("weights");
    ReadAxes(w, "perceived", kAx, &s.w_perceived, nonneg);
    ReadAxes(w, "position", kDof, &s.w_position, nonneg);
    ReadAxes(w, "velocity", kDof, &s.w_velocity, nonneg);
    ReadAxes(w, "input", kIn, &s.w_input, nonneg);
    ReadAxes(w, "input_rate", kIn, &s.w_input_rate, nonneg);
    w.Finish();
  }
  if (map.Has("limits")) {
    auto l = map.Map("limits");
    ReadAxes(l, "position", kDof, &s.position, pos);
    ReadAxes(l, "velocity", kDof, &s.velocity, pos);
    ReadAxes(l, "acceleration", kIn, &s.acceleration, pos);
    s.tilt_angle = l.Number("tilt_angle", s.tilt_angle, pos);
    s.tilt_rate = l.Number("tilt_rate", s.tilt_rate, pos);
    s.leg_margin = l.Number("leg_margin", s.leg_margin, nonneg);
    s.leg_speed_margin = l.Number("leg_speed_margin", s.leg_speed_margin, nonneg);
    l.Finish();
  }
  if (map.Has("solver")) {
    auto v = map.Map("solver");
    s.max_iter = static_cast<int>(v.Integer("max_iter", s.max_iter, io::Range::Closed(1, 1000)));
    s.eps_abs = v.Number("eps_abs", s.eps_abs, pos);
    s.fault_ticks = static_cast<int>(v.Integer("fault_ticks", s.fault_ticks, io::Range::Closed(1, 1e6)));
    v.Finish();
  }
  map.Finish();
  s.Validate();
  return s;
}

washout::ChainSpec MpcChainFromYaml(io::YamlMap& map) {
  washout::ChainSpec c;
  c.source = map.file();
  MpcSpec s = MpcSpecFromYaml(map);
  c.cabin_point = s.cabin_point;  // where cue and omct evaluate the cue
  c.stage = std::make_shared<MpcFactory>(std::move(s));
  return c;
}

void RegisterMpcChainType() { config::RegisterChainType("mpc", &MpcChainFromYaml); }

const MpcPlanner* PlannerOf(const washout::WashoutChain& chain) {
  return dynamic_cast<const MpcPlanner*>(chain.stage());
}

bool FallbackFault(const washout::WashoutChain& chain) noexcept {
  const MpcPlanner* p = PlannerOf(chain);  // a dynamic_cast: no allocation
  return p != nullptr && p->fault();
}

}  // namespace cybercue::mpc
