#include "cybercue/platform/limiter.h"

#include <cmath>

#include "cybercue/error.h"

namespace cybercue::platform {
namespace {

// Regula falsi (Illinois) for f(x) = target on [lo, hi] with f(lo) <= target
// < f(hi). Returns the largest x found with f(x) <= target (feasible side).
// `keep()` is called right after each evaluation that lands on the feasible
// side and becomes the new lower end, so the caller can keep what f computed
// there (the IK) instead of recomputing it for the returned x.
// Stops on the first feasible iterate within kRelTol of the target. The
// iteration aims at target - kRelTol/2, the middle of the accepted window,
// so a secant step that lands just past the target does not have to be
// followed by an extra step from the feasible side. It also stops once the
// bracket is narrower than kXTol (a fraction of the step, which spans
// [0, 1]); that only happens when f jumps (the stroke guard of stage 2
// returns +inf), where bisection would otherwise run to kMaxIter.
template <typename F, typename K>
double SolveFeasible(F f, K keep, double target, double lo, double f_lo, double hi, double f_hi) noexcept {
  constexpr int kMaxIter = 40;
  constexpr double kRelTol = 1e-6;  // of usage: ~0.6 um of leg on the shipped platform
  constexpr double kXTol = 1e-7;    // of the step: <= 1e-7 of one tick's leg motion
  const double tol = kRelTol * (target > 0 ? target : 1.0);
  const double aim = target - 0.5 * tol;
  double glo = f_lo - aim, ghi = f_hi - aim;
  int side = 0;
  for (int it = 0; it < kMaxIter && hi - lo > kXTol; ++it) {
    double x = (glo * hi - ghi * lo) / (glo - ghi);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx <= target && fx >= target - tol) {  // in the window: done
      keep();
      return x;
    }
    const double gx = fx - aim;
    if (gx <= 0.0) {
      keep();
      lo = x;
      glo = gx;
      if (side == -1) ghi *= 0.5;
      side = -1;
    } else if (gx > 0.0) {
      hi = x;
      ghi = gx;
      if (side == 1) glo *= 0.5;
      side = 1;
    } else {  // NaN: shrink towards the feasible end
      hi = x;
    }
  }
  return lo;
}

}  // namespace

SetpointLimiter::SetpointLimiter(const StewartPlatform& platform, const LimiterParams& params, double dt)
    : sp_(platform), knee_(params.knee), dt_(dt) {
  if (!(knee_ > 0.0 && knee_ < 1.0))
    throw InputError(platform.geometry().source + ": key 'limiter.knee': must be in (0, 1)");
  if (!(std::isfinite(dt) && dt > 0.0)) throw InputError("limiter: dt must be > 0");
  max_step_ = platform.geometry().leg_speed_max * dt;
  Reset(Pose::Zero());
}

void SetpointLimiter::Reset(const Pose& current) noexcept {
  out_.pose = current;
  out_.legs = sp_.InverseKinematics(current);
  out_.limited = false;
}

double SetpointLimiter::SoftKnee(double u) const noexcept {
  if (u <= knee_) return u;
  const double span = 1.0 - knee_;
  return knee_ + span * std::tanh((u - knee_) / span);
}

bool SetpointLimiter::Gate(const Pose& q, const Legs& l) const noexcept {
  if (!q.allFinite() || !sp_.InRange(l)) return false;
  for (int i = 0; i < 6; ++i)
    if (!(std::abs(l[i] - out_.legs[i]) <= max_step_)) return false;
  return true;
}

bool SetpointLimiter::Follow(const Pose& pose) noexcept {
  const Legs l = sp_.InverseKinematics(pose);
  out_.limited = false;
  if (!Gate(pose, l)) {
    ++gate_holds_;
    out_.limited = true;
    return false;
  }
  out_.pose = pose;
  out_.legs = l;
  return true;
}

const LimitedSetpoint& SetpointLimiter::Step(const Pose& desired) noexcept {
  bool limited = false;
  // The solvers evaluate IK at each trial pose; the pose and legs of the
  // accepted (feasible) one are kept, so legs = IK(pose) holds bit for bit
  // without a further IK call.
  Pose q_try;
  Legs l_try;
  // 1. Stroke.
  Pose q1 = desired;
  Legs l1 = sp_.InverseKinematics(q1);
  const double u = sp_.LengthUsage(l1);
  if (!(u <= knee_)) {
    limited = true;
    if (!desired.allFinite() || std::isnan(u)) {
      q1 = out_.pose;  // nothing sensible was asked: hold
      l1 = out_.legs;  // = IK(out_.pose)
    } else {
      const double target = SoftKnee(u);
      bool kept = false;
      auto usage = [&](double s) {
        q_try = s * desired;
        l_try = sp_.InverseKinematics(q_try);
        return sp_.LengthUsage(l_try);
      };
      auto keep = [&] {
        q1 = q_try;
        l1 = l_try;
        kept = true;
      };
      const double s = SolveFeasible(usage, keep, target, 0.0, 0.0, 1.0, u);
      if (!kept) {  // no feasible iterate: s = 0
        q1 = s * desired;
        l1 = sp_.InverseKinematics(q1);
      }
    }
  }
  // 2. Speed.
  Pose q = q1;
  Legs l = l1;
  const double w = (l1 - out_.legs).cwiseAbs().maxCoeff() / max_step_;
  if (!(w <= knee_)) {
    limited = true;
    const double target = SoftKnee(w);
    const Pose from = out_.pose, delta = q1 - out_.pose;
    const Legs l_prev = out_.legs;
    bool kept = false;
    // Speed usage, and never more than the stroke allows on the way.
    auto usage = [&](double b) {
      q_try = from + b * delta;
      l_try = sp_.InverseKinematics(q_try);
      const double speed = (l_try - l_prev).cwiseAbs().maxCoeff() / max_step_;
      return sp_.LengthUsage(l_try) > 1.0 ? static_cast<double>(INFINITY) : speed;
    };
    auto keep = [&] {
      q = q_try;
      l = l_try;
      kept = true;
    };
    // f(1) is w: IK(q1) is already known (and within the stroke).
    const double b = SolveFeasible(usage, keep, target, 0.0, 0.0, 1.0, w);
    if (!kept) {  // no feasible iterate: b = 0
      q = from + b * delta;
      l = sp_.InverseKinematics(q);
    }
  }
  // 3. Gate.
  if (Gate(q, l)) {
    out_.pose = q;
    out_.legs = l;
  } else {
    ++gate_holds_;
    limited = true;
  }
  out_.limited = limited;
  return out_;
}

}  // namespace cybercue::platform
