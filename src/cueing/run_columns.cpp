#include "cybercue/cueing/run_columns.h"

#include <numbers>

#include "cybercue/cueing/simulator_cue.h"
#include "cybercue/units.h"

namespace cybercue::cueing {

io::ExtraColumns SimulatorCueColumns(const std::vector<task::RunRow>& rows, const Eigen::Vector3d& cabin_point,
                                     double dt) {
  io::ExtraColumns x;
  x.names = {"f_x_sim", "f_y_sim", "f_z_sim", "p_sim", "q_sim", "r_sim"};
  x.values.assign(6, std::vector<double>(rows.size(), 0.0));
  std::vector<washout::Pose> poses(rows.size());
  for (size_t k = 0; k < rows.size(); ++k)
    for (int i = 0; i < 6; ++i) poses[k][i] = rows[k].pose[i];
  const auto cues = CueTrajectory(poses, cabin_point, dt);  // empty below 3 rows: zeros
  for (size_t k = 0; k < cues.size(); ++k)
    for (int i = 0; i < 6; ++i) x.values[static_cast<size_t>(i)][k] = cues[k][i] * (i >= 3 ? kRadToDeg : 1.0);
  return x;
}

}  // namespace cybercue::cueing
