#pragma once
// Stewart platform (6-6 hexapod) geometry and kinematics.
//
// Frames (aerospace): x forward, y right, z down. The base frame origin is the
// centroid of the base joints b_i; the platform frame origin is the centroid
// of the platform joints p_i. At neutral the platform origin sits at
// (0, 0, -h) in the base frame, h = neutral_height.
// A pose q = (x, y, z, roll, pitch, yaw) is the displacement of the platform
// origin from neutral (m) and the Euler angles (rad), R = Rz(yaw) Ry(pitch) Rx(roll).
//   Inverse kinematics:  l_i = || (0,0,-h) + (x,y,z) + R p_i - b_i ||   (m)
//   Jacobian:            J = dl/dq (6 x 6; columns x,y,z in m/m, roll,pitch,yaw
//                        in m/rad), so leg rates are l_dot = J(q) q_dot (m/s)
//                        for pose rates q_dot (m/s and Euler-angle rates, rad/s).
//   Forward kinematics:  Newton-Raphson q <- q - J(q)^-1 (l(q) - l*), from a
//                        guess (the last pose), until max_i |l_i(q) - l*_i| <
//                        1e-9 m; otherwise an error status, never a pose.
//
// Geometry YAML (config/platform/*.yaml; unknown keys are errors):
//   base_joints:      6 x [x, y, z]   m, base frame
//   platform_joints:  6 x [x, y, z]   m, platform frame
//   neutral_height:   h               m, > 0
//   leg_length:       {min, max}      m, 0 < min < max
//   leg_speed_max:    v               m/s, > 0
// plus the optional motion-system sections read by LoadPlatformConfig
// (platform_config.h).
#include <array>
#include <string>

#include <Eigen/Core>

#include "cybercue/washout/aircraft_motion.h"

namespace cybercue::platform {

using washout::Pose;
using Legs = Eigen::Matrix<double, 6, 1>;      // leg lengths l1..l6, m
using Jacobian = Eigen::Matrix<double, 6, 6>;  // dl/dq

struct StewartGeometry {
  std::string source;                              // file name, for messages
  std::array<Eigen::Vector3d, 6> base_joints;      // m, base frame
  std::array<Eigen::Vector3d, 6> platform_joints;  // m, platform frame
  double neutral_height = 0.0;                     // m
  double leg_min = 0.0, leg_max = 0.0;             // m
  double leg_speed_max = 0.0;                      // m/s
};

// Empty if the geometry is valid; otherwise sets *key to the offending YAML
// key and returns the problem (joints not at a centroid origin, coincident
// joints, a degenerate layout with a singular Jacobian at neutral, min >= max,
// neutral legs outside [min, max], non-positive values).
std::string GeometryProblem(const StewartGeometry& g, std::string* key);

enum class FkStatus { kConverged, kMaxIterations, kSingular, kDiverged, kBadInput };
const char* FkStatusName(FkStatus s);

struct FkResult {
  Pose pose = Pose::Zero();  // valid only if ok()
  FkStatus status = FkStatus::kBadInput;
  int iterations = 0;
  double residual = 0.0;  // max_i |l_i(pose) - l*_i|, m
  bool ok() const { return status == FkStatus::kConverged; }
};

class StewartPlatform {
 public:
  static constexpr double kFkTolerance = 1e-9;  // m, residual bound of FK
  static constexpr int kFkMaxIterations = 30;

  // Throws InputError "<source>: key '<key>': <problem>" for a bad geometry.
  explicit StewartPlatform(const StewartGeometry& g);

  // Runs in the tick: no allocation, no locks.
  Legs InverseKinematics(const Pose& q) const noexcept;
  // IK and the Jacobian at q in one pass. Runs in the tick: no allocation.
  void InverseKinematics(const Pose& q, Legs* legs, Jacobian* jac) const noexcept;
  // Runs in the tick: no allocation, no locks.
  Jacobian JacobianAt(const Pose& q) const noexcept;
  // Leg rates l_dot = J(q) q_dot, m/s. Runs in the tick: no allocation.
  Legs LegRates(const Pose& q, const Pose& q_dot) const noexcept;
  // Newton-Raphson from `guess`; see the header comment. Never throws; check
  // ok(). Runs in the tick: no allocation, no locks.
  FkResult ForwardKinematics(const Legs& lengths, const Pose& guess) const noexcept;

  const StewartGeometry& geometry() const { return g_; }
  const Legs& neutral_legs() const { return neutral_legs_; }
  // The settled (lowest) position: pure heave down until the shortest leg is
  // at leg_min. Legs there are within [min, max].
  const Pose& park_pose() const { return park_pose_; }
  // Fraction of the available stroke a set of legs uses, per leg measured from
  // neutral towards the limit it approaches: 0 at neutral, 1 at min or max.
  double LengthUsage(const Legs& l) const noexcept;
  bool InRange(const Legs& l) const noexcept;

 private:
  StewartGeometry g_;
  Legs neutral_legs_;
  Pose park_pose_;
  Legs up_span_, down_span_;  // max - l0, l0 - min, m
};

// Rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d EulerToRotation(double roll, double pitch, double yaw);

}  // namespace cybercue::platform
