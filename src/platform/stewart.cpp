#include "cybercue/platform/stewart.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "cybercue/error.h"

namespace cybercue::platform {
namespace {

struct Trig {
  double cr, sr, cp, sp, cy, sy;
  explicit Trig(const Pose& q)
      : cr(std::cos(q[3])),
        sr(std::sin(q[3])),
        cp(std::cos(q[4])),
        sp(std::sin(q[4])),
        cy(std::cos(q[5])),
        sy(std::sin(q[5])) {}
};

Eigen::Matrix3d Rot(const Trig& t) {
  Eigen::Matrix3d R;
  R << t.cy * t.cp, t.cy * t.sp * t.sr - t.sy * t.cr, t.cy * t.sp * t.cr + t.sy * t.sr, t.sy * t.cp,
      t.sy * t.sp * t.sr + t.cy * t.cr, t.sy * t.sp * t.cr - t.cy * t.sr, -t.sp, t.cp * t.sr, t.cp * t.cr;
  return R;
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

}  // namespace

Eigen::Matrix3d EulerToRotation(double roll, double pitch, double yaw) {
  Pose q;
  q << 0, 0, 0, roll, pitch, yaw;
  return Rot(Trig(q));
}

const char* FkStatusName(FkStatus s) {
  switch (s) {
    case FkStatus::kConverged:
      return "converged";
    case FkStatus::kMaxIterations:
      return "did not converge within the iteration limit";
    case FkStatus::kSingular:
      return "Jacobian is singular (platform at or near a singularity)";
    case FkStatus::kDiverged:
      return "Newton iteration diverged";
    case FkStatus::kBadInput:
      return "leg lengths or guess are not finite";
  }
  return "?";
}

std::string GeometryProblem(const StewartGeometry& g, std::string* key) {
  auto fail = [&](const char* k, const std::string& why) {
    *key = k;
    return why;
  };
  constexpr double kCentroidTol = 1e-6;    // m
  constexpr double kMinSeparation = 1e-3;  // m, distinct joints
  for (int which = 0; which < 2; ++which) {
    const auto& j = which == 0 ? g.base_joints : g.platform_joints;
    const char* k = which == 0 ? "base_joints" : "platform_joints";
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : j) {
      if (!p.allFinite()) return fail(k, "joint coordinates must be finite");
      c += p / 6.0;
    }
    if (c.norm() > kCentroidTol)
      return fail(
          k, "centroid of the joints is " + Vec(c) + " m; the frame origin must be the centroid (shift the joints)");
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        if ((j[a] - j[b]).norm() < kMinSeparation)
          return fail(
              k, "joints " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " coincide: degenerate layout");
  }
  if (!(std::isfinite(g.neutral_height) && g.neutral_height > 0))
    return fail("neutral_height", "must be finite and > 0");
  if (!(std::isfinite(g.leg_min) && g.leg_min > 0)) return fail("leg_length.min", "must be > 0");
  if (!(std::isfinite(g.leg_max) && g.leg_min < g.leg_max))
    return fail("leg_length",
                "min must be < max (min " + std::to_string(g.leg_min) + ", max " + std::to_string(g.leg_max) + ")");
  if (!(std::isfinite(g.leg_speed_max) && g.leg_speed_max > 0)) return fail("leg_speed_max", "must be finite and > 0");
  // Neutral legs and the Jacobian there.
  Jacobian J;
  Legs l0;
  const Eigen::Vector3d t(0, 0, -g.neutral_height);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d d = t + g.platform_joints[i] - g.base_joints[i];
    l0[i] = d.norm();
    const Eigen::Vector3d n = d / l0[i];
    J.block<1, 3>(i, 0) = n.transpose();
    J.block<1, 3>(i, 3) = g.platform_joints[i].cross(n).transpose();  // R = I at neutral
  }
  Eigen::JacobiSVD<Jacobian> svd(J);
  const auto s = svd.singularValues();
  constexpr double kMaxCondition = 1e6;
  if (!(s[5] > 0) || s[0] / s[5] > kMaxCondition) {
    std::ostringstream os;
    os << "degenerate layout: the Jacobian at neutral is singular (condition number "
       << (s[5] > 0 ? s[0] / s[5] : INFINITY) << "); the six legs do not constrain all 6 DOF";
    return fail("platform_joints", os.str());
  }
  for (int i = 0; i < 6; ++i) {
    if (!(l0[i] > g.leg_min && l0[i] < g.leg_max)) {
      std::ostringstream os;
      os << "neutral pose is outside the leg range: leg " << i + 1 << " is " << l0[i]
         << " m at neutral, leg_length is [" << g.leg_min << ", " << g.leg_max << "] m";
      return fail("neutral_height", os.str());
    }
  }
  return {};
}

StewartPlatform::StewartPlatform(const StewartGeometry& g) : g_(g) {
  std::string key;
  const std::string problem = GeometryProblem(g, &key);
  if (!problem.empty()) throw InputError(g.source + ": key '" + key + "': " + problem);
  neutral_legs_ = InverseKinematics(Pose::Zero());
  for (int i = 0; i < 6; ++i) {
    up_span_[i] = g_.leg_max - neutral_legs_[i];
    down_span_[i] = neutral_legs_[i] - g_.leg_min;
  }
  // Settled position: bisection on heave z in [0, h] for min_i l_i(z) = leg_min,
  // keeping the side where all legs are >= leg_min.
  double lo = 0.0, hi = g_.neutral_height;
  auto shortest = [&](double z) {
    Pose q = Pose::Zero();
    q[2] = z;
    return InverseKinematics(q).minCoeff();
  };
  if (shortest(hi) >= g_.leg_min) {
    lo = hi;
  } else {
    for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shortest(mid) >= g_.leg_min ? lo : hi) = mid;
    }
  }
  park_pose_ = Pose::Zero();
  park_pose_[2] = lo;
}

Legs StewartPlatform::InverseKinematics(const Pose& q) const noexcept {
  const Eigen::Matrix3d R = Rot(Trig(q));
  const Eigen::Vector3d t(q[0], q[1], q[2] - g_.neutral_height);
  Legs l;
  for (int i = 0; i < 6; ++i) l[i] = (t + R * g_.platform_joints[i] - g_.base_joints[i]).norm();
  return l;
}

void StewartPlatform::InverseKinematics(const Pose& q, Legs* legs, Jacobian* jac) const noexcept {
  const Trig tr(q);
  const Eigen::Matrix3d R = Rot(tr);
  // Partial derivatives of R with respect to roll, pitch and yaw.
  Eigen::Matrix3d Rx, Ry, Rz, dRx, dRy, dRz;
  Rx << 1, 0, 0, 0, tr.cr, -tr.sr, 0, tr.sr, tr.cr;
  Ry << tr.cp, 0, tr.sp, 0, 1, 0, -tr.sp, 0, tr.cp;
  Rz << tr.cy, -tr.sy, 0, tr.sy, tr.cy, 0, 0, 0, 1;
  dRx << 0, 0, 0, 0, -tr.sr, -tr.cr, 0, tr.cr, -tr.sr;
  dRy << -tr.sp, 0, tr.cp, 0, 0, 0, -tr.cp, 0, -tr.sp;
  dRz << -tr.sy, -tr.cy, 0, tr.cy, -tr.sy, 0, 0, 0, 0;
  const Eigen::Matrix3d Droll = Rz * Ry * dRx, Dpitch = Rz * dRy * Rx, Dyaw = dRz * Ry * Rx;
  const Eigen::Vector3d t(q[0], q[1], q[2] - g_.neutral_height);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d& p = g_.platform_joints[i];
    const Eigen::Vector3d d = t + R * p - g_.base_joints[i];
    const double l = d.norm();
    (*legs)[i] = l;
    const Eigen::Vector3d n = d / l;
    jac->block<1, 3>(i, 0) = n.transpose();
    (*jac)(i, 3) = n.dot(Droll * p);
    (*jac)(i, 4) = n.dot(Dpitch * p);
    (*jac)(i, 5) = n.dot(Dyaw * p);
  }
}

Jacobian StewartPlatform::JacobianAt(const Pose& q) const noexcept {
  Legs l;
  Jacobian J;
  InverseKinematics(q, &l, &J);
  return J;
}

Legs StewartPlatform::LegRates(const Pose& q, const Pose& q_dot) const noexcept { return JacobianAt(q) * q_dot; }

FkResult StewartPlatform::ForwardKinematics(const Legs& target, const Pose& guess) const noexcept {
  FkResult r;
  if (!target.allFinite() || !guess.allFinite()) return r;  // kBadInput
  Pose q = guess;
  Legs l;
  Jacobian J;
  InverseKinematics(q, &l, &J);
  Legs err = l - target;
  double res = err.cwiseAbs().maxCoeff();
  constexpr double kMinRcond = 1e-12;
  constexpr double kDivergedStep = 10.0;  // m or rad: no real platform moves that far
  for (int it = 0; it < kFkMaxIterations; ++it) {
    r.iterations = it;
    if (res < kFkTolerance) {
      r.pose = q;
      r.status = FkStatus::kConverged;
      r.residual = res;
      return r;
    }
    Eigen::PartialPivLU<Jacobian> lu(J);
    if (!(lu.rcond() > kMinRcond)) {
      r.status = FkStatus::kSingular;
      r.residual = res;
      return r;
    }
    const Pose step = lu.solve(err);
    // Damped step: halve until the residual does not grow (at most 8 times).
    double alpha = 1.0;
    Pose q_new;
    double res_new = res;
    for (int ls = 0; ls < 8; ++ls, alpha *= 0.5) {
      q_new = q - alpha * step;
      InverseKinematics(q_new, &l, &J);
      err = l - target;
      res_new = err.cwiseAbs().maxCoeff();
      if (res_new < res) break;
    }
    q = q_new;
    res = res_new;
    if (!q.allFinite() || !(res == res) || (q - guess).cwiseAbs().maxCoeff() > kDivergedStep) {
      r.status = FkStatus::kDiverged;
      r.residual = res;
      return r;
    }
  }
  r.iterations = kFkMaxIterations;
  if (res < kFkTolerance) {
    r.pose = q;
    r.status = FkStatus::kConverged;
  } else {
    r.status = FkStatus::kMaxIterations;
  }
  r.residual = res;
  return r;
}

double StewartPlatform::LengthUsage(const Legs& l) const noexcept {
  double u = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double d = l[i] - neutral_legs_[i];
    const double ui = d >= 0 ? d / up_span_[i] : -d / down_span_[i];
    if (std::isnan(ui)) return ui;  // NaN legs: unusable, never "in range"
    u = std::max(u, ui);
  }
  return u;
}

bool StewartPlatform::InRange(const Legs& l) const noexcept {
  for (int i = 0; i < 6; ++i)
    if (!(l[i] >= g_.leg_min && l[i] <= g_.leg_max)) return false;
  return true;
}

}  // namespace cybercue::platform
