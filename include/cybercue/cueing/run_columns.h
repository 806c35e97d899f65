#pragma once
// Optional run-CSV columns of what the simulator pilot felt: f_x_sim, f_y_sim,
// f_z_sim (m/s^2, cabin axes, minus level 1 g) and p_sim, q_sim, r_sim (deg/s,
// like the run file's other angles), from the rows' pose setpoints at the
// chain's cabin reference point (simulator_cue.h; the end rows repeat their
// neighbours). Pass the result as WriteRunCsv's `extra`: the standard columns
// are unchanged, these follow them. Offline (after the run), not in the tick.
#include <vector>

#include <Eigen/Core>

#include "cybercue/io/run_csv.h"
#include "cybercue/task/roll_tracking_task.h"

namespace cybercue::cueing {

io::ExtraColumns SimulatorCueColumns(const std::vector<task::RunRow>& rows, const Eigen::Vector3d& cabin_point,
                                     double dt);

}  // namespace cybercue::cueing
