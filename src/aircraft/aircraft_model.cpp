#include "cybercue/aircraft/aircraft_model.h"

#include <cmath>
#include <stdexcept>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace cybercue::aircraft {

IntegratorKind ParseIntegratorKind(const std::string& s) {
  if (s == "exact") return IntegratorKind::kExact;
  if (s == "arkode") return IntegratorKind::kArkode;
  if (s == "cvode") return IntegratorKind::kCvode;
  throw std::invalid_argument("unknown integrator '" + s + "' (expected exact, arkode or cvode)");
}

std::string ToString(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kExact:
      return "exact";
    case IntegratorKind::kArkode:
      return "arkode";
    case IntegratorKind::kCvode:
      return "cvode";
  }
  return "?";
}

signal::Multisine PreshapeDisturbance(const signal::Multisine& r, const signal::TransferFunction& tf) {
  signal::Multisine out = r;
  for (size_t k = 0; k < r.size(); ++k) {
    const auto h = signal::FrequencyResponse(tf, r.omega[k]);
    out.amplitude[k] = r.amplitude[k] / std::abs(h);
    out.phase[k] = r.phase[k] - std::arg(h);
  }
  return out;
}

// ---------------------------------------------------------------------------
class IntegratorBackend {
 public:
  virtual ~IntegratorBackend() = default;
  virtual void Reset() noexcept = 0;
  // Advance the state from t0 to t1 with the stick contribution v = Ks u held.
  // Runs in the tick. Returns false on solver failure.
  virtual bool Advance(double t0, double t1, double v) noexcept = 0;
  virtual const double* x() const noexcept = 0;
  // fd_u at the current time if the integrator carries it in its state (the
  // exact path's oscillator bank), saving the sines; NaN otherwise.
  virtual double DisturbanceNow() const noexcept { return std::nan(""); }
};

namespace {

// Shared right-hand side for the SUNDIALS paths.
struct RhsData {
  const Eigen::MatrixXd* A;
  const Eigen::MatrixXd* B;
  const signal::Multisine* fd;
  double v = 0.0;
  int n = 0;
};

int Rhs(double t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<RhsData*>(user);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  const double in = d->v + d->fd->Value(t);
  const auto& A = *d->A;
  for (int i = 0; i < d->n; ++i) {
    double acc = (*d->B)(i, 0) * in;
    for (int j = 0; j < d->n; ++j) acc += A(i, j) * x[j];
    dx[i] = acc;
  }
  return 0;
}

void SilentErrHandler(int, const char*, const char*, char*, void*) {}

class SundialsBase : public IntegratorBackend {
 protected:
  SundialsBase(const signal::StateSpace& ss, const signal::Multisine& fd) {
    data_.A = &ss.A;
    data_.B = &ss.B;
    data_.fd = &fd;
    data_.n = ss.order();
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(std::max(data_.n, 1), ctx_);
    N_VConst(0.0, y_);
  }
  ~SundialsBase() override {
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  const double* x() const noexcept override { return N_VGetArrayPointer(y_); }
  void Reset() noexcept override { N_VConst(0.0, y_); }

  RhsData data_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
};

class ArkodeIntegrator final : public SundialsBase {
 public:
  ArkodeIntegrator(const signal::StateSpace& ss, const signal::Multisine& fd, const IntegratorParams& p)
      : SundialsBase(ss, fd) {
    mem_ = ERKStepCreate(Rhs, 0.0, y_, ctx_);
    if (!mem_) throw std::runtime_error("ERKStepCreate failed");
    ERKStepSStolerances(mem_, p.rtol, p.atol);
    ERKStepSetUserData(mem_, &data_);
    ERKStepSetMaxNumSteps(mem_, 100000);
    ERKStepSetErrHandlerFn(mem_, SilentErrHandler, nullptr);
    if (p.order > 0) ERKStepSetOrder(mem_, p.order);
  }
  ~ArkodeIntegrator() override { ERKStepFree(&mem_); }
  // ERKStepReset (each tick) keeps the step-size history, so the first tick
  // after a run would start from the last run's step: not the state of a new
  // integrator. ERKStepSetInitStep(0) clears it (and allocates nothing;
  // ERKStepReInit would clear it too but allocates, tests/host/tick_rules_test).
  void Reset() noexcept override {
    SundialsBase::Reset();
    ERKStepSetInitStep(mem_, 0.0);
  }
  bool Advance(double t0, double t1, double v) noexcept override {
    data_.v = v;
    if (ERKStepReset(mem_, t0, y_) < 0) return false;
    ERKStepSetStopTime(mem_, t1);
    double tret = t0;
    return ERKStepEvolve(mem_, t1, y_, &tret, ARK_NORMAL) >= 0;
  }

 private:
  void* mem_ = nullptr;
};

class CvodeIntegrator final : public SundialsBase {
 public:
  CvodeIntegrator(const signal::StateSpace& ss, const signal::Multisine& fd, const IntegratorParams& p)
      : SundialsBase(ss, fd) {
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    if (!mem_) throw std::runtime_error("CVodeCreate failed");
    CVodeInit(mem_, Rhs, 0.0, y_);
    CVodeSStolerances(mem_, p.rtol, p.atol);
    CVodeSetUserData(mem_, &data_);
    CVodeSetMaxNumSteps(mem_, 100000);
    CVodeSetErrHandlerFn(mem_, SilentErrHandler, nullptr);
    nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    CVodeSetNonlinearSolver(mem_, nls_);
  }
  ~CvodeIntegrator() override {
    CVodeFree(&mem_);
    if (nls_) SUNNonlinSolFree(nls_);
  }
  bool Advance(double t0, double t1, double v) noexcept override {
    data_.v = v;
    if (CVodeReInit(mem_, t0, y_) < 0) return false;
    CVodeSetStopTime(mem_, t1);  // cleared after each return in 6.4.1
    double tret = t0;
    return CVode(mem_, t1, y_, &tret, CV_NORMAL) >= 0;
  }

 private:
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
};

// z = [x; s_1, c_1, ..., s_N, c_N] with s_k = sin(w_k t + p_k), c_k = cos(...).
class ExactIntegrator final : public IntegratorBackend {
 public:
  ExactIntegrator(const signal::StateSpace& ss, const signal::Multisine& fd, double dt) : fd_(fd), n_(ss.order()) {
    const int N = static_cast<int>(fd.size());
    const int m = n_ + 2 * N;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
    A.topLeftCorner(n_, n_) = ss.A;
    for (int k = 0; k < N; ++k) {
      A.block(0, n_ + 2 * k, n_, 1) = ss.B * fd.amplitude[k];
      A(n_ + 2 * k, n_ + 2 * k + 1) = fd.omega[k];
      A(n_ + 2 * k + 1, n_ + 2 * k) = -fd.omega[k];
    }
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, 1);
    B.topRows(n_) = ss.B;
    const auto zoh = signal::DiscretizeZoh(A, B, dt);
    phi_ = zoh.Phi;
    gamma_ = zoh.Gamma.col(0);
    z_.resize(m);
    tmp_.resize(m);
    Reset();
  }
  void Reset() noexcept override {
    z_.setZero();
    for (size_t k = 0; k < fd_.size(); ++k) {
      z_(n_ + 2 * static_cast<int>(k)) = std::sin(fd_.phase[k]);
      z_(n_ + 2 * static_cast<int>(k) + 1) = std::cos(fd_.phase[k]);
    }
  }
  bool Advance(double, double, double v) noexcept override {
    tmp_.noalias() = phi_ * z_;
    tmp_.noalias() += gamma_ * v;
    z_.swap(tmp_);
    return true;
  }
  const double* x() const noexcept override { return z_.data(); }
  double DisturbanceNow() const noexcept override {
    double acc = 0.0;
    for (size_t k = 0; k < fd_.size(); ++k) acc += fd_.amplitude[k] * z_(n_ + 2 * static_cast<int>(k));
    return acc;
  }

 private:
  signal::Multisine fd_;
  int n_;
  Eigen::MatrixXd phi_;
  Eigen::VectorXd gamma_, z_, tmp_;
};

}  // namespace

// ---------------------------------------------------------------------------
AircraftModel::AircraftModel(const AircraftParams& params) : params_(params) {
  signal::ValidateTransferFunction(params_.tf);
  if (!(params_.dt > 0.0) || !std::isfinite(params_.dt)) throw std::invalid_argument("dt must be positive and finite");
  if (!std::isfinite(params_.stick_gain)) throw std::invalid_argument("stick gain must be finite");
  ss_ = signal::Realize(params_.tf);
  if (ss_.order() == 0) throw std::invalid_argument("aircraft model must have at least one state");
  c_ = ss_.C.row(0);
  ca_ = c_ * ss_.A;
  ca2_ = ca_ * ss_.A;
  cb_ = (ss_.C * ss_.B)(0, 0);
  cab_ = ca_.dot(ss_.B.col(0));
  switch (params_.integrator.kind) {
    case IntegratorKind::kExact:
      integrator_ = std::make_unique<ExactIntegrator>(ss_, params_.input_disturbance, params_.dt);
      break;
    case IntegratorKind::kArkode:
      integrator_ = std::make_unique<ArkodeIntegrator>(ss_, params_.input_disturbance, params_.integrator);
      break;
    case IntegratorKind::kCvode:
      integrator_ = std::make_unique<CvodeIntegrator>(ss_, params_.input_disturbance, params_.integrator);
      break;
  }
  // SUNDIALS allocates its workspace on the first step (~50 mallocs for
  // ARKODE), which would fall into the first tick of a run. Take one step of
  // zero input here, outside the tick, and come back to rest: Reset() gives
  // the state of a fresh integrator bit for bit (tests/task/recorded_stick_test,
  // TaskResetTest), and tests/host/tick_rules_test counts the mallocs.
  if (params_.integrator.kind != IntegratorKind::kExact) (void)integrator_->Advance(0.0, params_.dt, 0.0);
  Reset();
}

AircraftModel::~AircraftModel() = default;

void AircraftModel::Reset() noexcept {
  integrator_->Reset();
  k_ = 0;
  last_u_ = 0.0;
  failed_ = false;
  UpdateInput();
}

void AircraftModel::UpdateInput() noexcept {
  double fd = integrator_->DisturbanceNow();
  if (std::isnan(fd)) fd = params_.input_disturbance.Value(time());
  v_ = params_.stick_gain * last_u_ + fd;
}

void AircraftModel::Step(double u) noexcept {
  if (failed_) return;
  const double t0 = TickTime(k_, params_.dt);
  const double t1 = TickTime(k_ + 1, params_.dt);
  if (!integrator_->Advance(t0, t1, params_.stick_gain * u)) {
    failed_ = true;
    return;
  }
  last_u_ = u;
  ++k_;
  UpdateInput();
}

Eigen::Map<const Eigen::VectorXd> AircraftModel::state() const { return {integrator_->x(), ss_.order()}; }

double AircraftModel::roll() const noexcept { return c_.dot(state()) + ss_.D(0, 0) * v_; }

double AircraftModel::roll_rate() const noexcept { return ca_.dot(state()) + cb_ * v_; }

double AircraftModel::roll_accel() const noexcept { return ca2_.dot(state()) + cab_ * v_; }

}  // namespace cybercue::aircraft
