#include "cybercue/cueing/simulator_cue.h"

#include <cmath>
#include <string>

#include "cybercue/error.h"
#include "cybercue/platform/stewart.h"

namespace cybercue::cueing {

using washout::kGravity;
using washout::Pose;

SimCue CueFromPoses(const Pose& a, const Pose& b, const Pose& c, const Eigen::Vector3d& r, double dt) noexcept {
  const Eigen::Matrix3d Ra = platform::EulerToRotation(a[3], a[4], a[5]);
  const Eigen::Matrix3d Rb = platform::EulerToRotation(b[3], b[4], b[5]);
  const Eigen::Matrix3d Rc = platform::EulerToRotation(c[3], c[4], c[5]);
  const Eigen::Vector3d pa = a.head<3>() + Ra * r, pb = b.head<3>() + Rb * r, pc = c.head<3>() + Rc * r;
  Eigen::Vector3d acc = (pc - 2.0 * pb + pa) / (dt * dt);
  acc[2] -= kGravity;
  Eigen::Vector3d f = Rb.transpose() * acc;
  f[2] += kGravity;
  const Eigen::Vector3d rate = (c.tail<3>() - a.tail<3>()) / (2.0 * dt);
  const double sphi = std::sin(b[3]), cphi = std::cos(b[3]), sth = std::sin(b[4]), cth = std::cos(b[4]);
  SimCue out;
  out.fx = f[0];
  out.fy = f[1];
  out.fz = f[2];
  out.p = rate[0] - sth * rate[2];
  out.q = cphi * rate[1] + sphi * cth * rate[2];
  out.r = -sphi * rate[1] + cphi * cth * rate[2];
  return out;
}

SimulatorCue::SimulatorCue(const Eigen::Vector3d& point, double dt) : point_(point), dt_(dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) throw InputError("simulator cue: dt must be > 0");
  if (!point.allFinite()) throw InputError("simulator cue: the reference point must be finite");
}

bool SimulatorCue::Step(const Pose& pose, SimCue* cue) noexcept {
  q_[0] = q_[1];
  q_[1] = q_[2];
  q_[2] = pose;
  if (++n_ < 3) return false;
  *cue = CueFromPoses(q_[0], q_[1], q_[2], point_, dt_);
  return true;
}

std::vector<SimCue> CueTrajectory(const std::vector<Pose>& poses, const Eigen::Vector3d& point, double dt) {
  std::vector<SimCue> out;
  if (poses.size() < 3) return out;
  if (!(std::isfinite(dt) && dt > 0.0)) throw InputError("simulator cue: dt must be > 0");
  out.resize(poses.size());
  for (size_t k = 1; k + 1 < poses.size(); ++k) out[k] = CueFromPoses(poses[k - 1], poses[k], poses[k + 1], point, dt);
  out.front() = out[1];
  out.back() = out[poses.size() - 2];
  return out;
}

}  // namespace cybercue::cueing
